// The realtime supervisor's state file (--state / --resume): round trip, and a clear error for a
// file that is not one, is incomplete, or belongs to another run.
#include <gtest/gtest.h>

#include <string>

#include "swarm/common/error.hpp"
#include "swarm/supervisor/supervisor.hpp"

namespace swarm::supervisor {
namespace {

ResumeState sample() {
    ResumeState s;
    s.run_id = 0x8000'0000'0000'0001ULL;
    s.epoch_ns = 1'766'400'000'123'456'789LL;
    s.duration = 14.0;
    s.seed = 7;
    s.phases = 3;
    s.commands_sent = 2;
    s.seq = 2;
    s.restarts = 1;
    return s;
}

TEST(ResumeState, RoundTripKeepsEveryField) {
    const ResumeState s = sample();
    const ResumeState r = parse_resume_state(to_json(s), "state.json");
    EXPECT_EQ(r.run_id, s.run_id);
    EXPECT_EQ(r.epoch_ns, s.epoch_ns);
    EXPECT_EQ(r.duration, s.duration);
    EXPECT_EQ(r.seed, s.seed);
    EXPECT_EQ(r.phases, s.phases);
    EXPECT_EQ(r.commands_sent, s.commands_sent);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.restarts, s.restarts);
}

void expect_error(const std::string& text, const std::string& part) {
    try {
        (void)parse_resume_state(text, "run/supervisor.state.json");
        FAIL() << "accepted: " << text;
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("run/supervisor.state.json"), std::string::npos) << what;
        EXPECT_NE(what.find(part), std::string::npos) << what;
    }
}

TEST(ResumeState, BadFilesAreConfigErrorsNamingFileAndField) {
    expect_error("", "not a JSON object");
    expect_error("[1, 2]", "not a JSON object");
    expect_error(R"({"format": "other", "version": 1})", "not a supervisor state file");
    std::string text = to_json(sample());
    const auto pos = text.find("\"epoch_ns\"");
    ASSERT_NE(pos, std::string::npos);
    expect_error(text.substr(0, pos) + "\"epoch_nsX\"" + text.substr(pos + 10), "'epoch_ns'");
    ResumeState s = sample();
    s.commands_sent = 4;  // more commands than phases
    expect_error(to_json(s), "out of range");
}

}  // namespace
}  // namespace swarm::supervisor
