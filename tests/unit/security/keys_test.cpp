// `swarm keys` (security/): the keystore openssl makes is one the vendors can load: every
// certificate chains to the identity CA, every document verifies against the permissions CA,
// each grant's subject is its certificate's subject, and agent i may write states only in
// partition agent/i. Checked with the openssl command line, independently of the code under test.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/mw/security.hpp"
#include "swarm/security/keystore.hpp"

namespace fs = std::filesystem;
using namespace swarm;

namespace {

std::string sh(const std::string& cmd, int* status = nullptr) {
    std::string out;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (p == nullptr) return out;
    std::array<char, 512> buf{};
    while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
    const int rc = pclose(p);
    if (status != nullptr) *status = rc;
    return out;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

class Keys : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("swarm-keys-test-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(Keys, EveryIdentityChainsAndEveryDocumentVerifies) {
    security::KeystoreOptions o;
    o.dir = dir_.string();
    o.agents = 3;
    const auto names = security::make_keystore(o);
    ASSERT_EQ(names.size(), 3u + 4u);  // agents, supervisor, recorder, launcher, replay
    const std::string ca = (dir_ / "ca").string();
    int st = -1;
    sh("openssl smime -verify -in " + (dir_ / "governance.p7s").string() + " -CAfile " + ca +
           "/permissions_ca.pem -out /dev/null",
       &st);
    EXPECT_EQ(st, 0) << "governance signature";
    for (const auto& n : names) {
        const auto f = mw::security_files(dir_.string(), n);  // every file is where mw looks
        const std::string v =
            sh("openssl verify -CAfile " + f.identity_ca + " " + f.identity_certificate, &st);
        EXPECT_EQ(st, 0) << n << ": " << v;
        const std::string xml =
            sh("openssl smime -verify -in " + f.permissions + " -CAfile " + f.permissions_ca, &st);
        EXPECT_EQ(st, 0) << n << " permissions signature";
        // The grant's subject is the certificate's (RFC 2253 order, as both vendors compare).
        const std::string subject =
            sh("openssl x509 -noout -subject -nameopt RFC2253 -in " + f.identity_certificate);
        EXPECT_NE(subject.find("CN=" + n + ",O=swarmfield"), std::string::npos) << subject;
        EXPECT_NE(xml.find("<subject_name>CN=" + n + ",O=swarmfield</subject_name>"),
                  std::string::npos);
        EXPECT_EQ(fs::status(f.private_key).permissions() & fs::perms::others_read,
                  fs::perms::none);
    }
    // The id binding: agent_1 publishes states only in agent/1; only the supervisor and replay
    // publish commands.
    const std::string a1 = slurp(dir_ / "identities/agent_1/permissions.xml");
    const auto pub = a1.find("<publish>");
    ASSERT_NE(pub, std::string::npos);
    const std::string first = a1.substr(pub, a1.find("</publish>", pub) - pub);
    EXPECT_NE(first.find("<topic>swarm_state</topic>"), std::string::npos);
    EXPECT_NE(first.find("<partition>agent/1</partition>"), std::string::npos);
    EXPECT_EQ(a1.find("agent/0"), std::string::npos);
    std::size_t at = 0;
    while ((at = a1.find("<publish>", at)) != std::string::npos) {
        const auto end = a1.find("</publish>", at);
        EXPECT_EQ(a1.substr(at, end - at).find("swarm_command"), std::string::npos);
        at = end;
    }
    const std::string gov = slurp(dir_ / "governance.xml");
    EXPECT_NE(gov.find("<allow_unauthenticated_participants>false"), std::string::npos);
    EXPECT_NE(gov.find("<enable_join_access_control>true"), std::string::npos);
}

TEST_F(Keys, AnExistingKeystoreIsNotOverwrittenAndKeepCaRotatesTheRest) {
    security::KeystoreOptions o;
    o.dir = dir_.string();
    o.agents = 1;
    security::make_keystore(o);
    const std::string ca = slurp(dir_ / "ca/identity_ca.pem");
    const std::string cert = slurp(dir_ / "identities/agent_0/cert.pem");
    EXPECT_THROW(security::make_keystore(o), ConfigError);
    o.keep_ca = true;
    o.agents = 2;
    security::make_keystore(o);
    EXPECT_EQ(slurp(dir_ / "ca/identity_ca.pem"), ca);
    EXPECT_NE(slurp(dir_ / "identities/agent_0/cert.pem"), cert);
    EXPECT_TRUE(fs::exists(dir_ / "identities/agent_1/permissions.p7s"));
}

TEST_F(Keys, BadOptionsAndMissingFilesAreConfigErrors) {
    security::KeystoreOptions o;
    o.dir = dir_.string();
    o.agents = 0;
    EXPECT_THROW(security::make_keystore(o), ConfigError);
    o.agents = 1;
    o.keep_ca = true;
    EXPECT_THROW(security::make_keystore(o), ConfigError);  // no CA to keep
    EXPECT_THROW((void)mw::security_files(dir_.string(), "agent_0"), ConfigError);
    o.keep_ca = false;
    security::make_keystore(o);
    EXPECT_THROW((void)mw::security_files(dir_.string(), "agent_7"), ConfigError);
    EXPECT_THROW((void)mw::security_files(dir_.string(), "../ca"), ConfigError);
    EXPECT_FALSE(mw::maybe_security("", "agent_0").has_value());
}

}  // namespace
