// Strict YAML for configuration files (probe findings 5 and 8): duplicate keys, non-scalar
// keys, several documents and deep nesting are errors with FILE:LINE, not silently resolved.
#include "swarm/common/yaml.hpp"

#include <gtest/gtest.h>

#include <string>

#include "swarm/common/error.hpp"

namespace swarm {
namespace {

std::string error_of(const std::string& text) {
    try {
        (void)load_yaml_strict(text, "f.yaml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(StrictYaml, AcceptsAPlainFile) {
    const auto n = load_yaml_strict("a: 1\nb: {c: [1, 2]}\n", "f.yaml");
    EXPECT_EQ(n["b"]["c"][1].as<int>(), 2);
    EXPECT_TRUE(load_yaml_strict("", "f.yaml").IsNull());
}

TEST(StrictYaml, ADuplicateKeyIsAnErrorAtItsLine) {
    EXPECT_EQ(error_of("a: 1\nb: 2\na: 3\n"), "f.yaml:3: duplicate key 'a' (first at line 1)");
    EXPECT_EQ(error_of("time:\n  dt: 0.1\n  dt: 0.2\n"),
              "f.yaml:3: duplicate key 'dt' (first at line 2)");
    EXPECT_EQ(error_of("phases:\n  - {mu: 1, mu: 2}\n"),
              "f.yaml:2: duplicate key 'mu' (first at line 2)");
    // Same name in different mappings is fine.
    EXPECT_EQ(error_of("a: {x: 1}\nb: {x: 2}\n"), "");
}

TEST(StrictYaml, AKeyMustBeAScalar) {
    EXPECT_EQ(error_of("? [1, 2]\n: 3\n"), "f.yaml:1: a key must be a plain name, not a list");
    EXPECT_EQ(error_of("a: 1\n? {b: 1}\n: 3\n"),
              "f.yaml:2: a key must be a plain name, not a mapping");
}

TEST(StrictYaml, OneDocumentOnly) {
    EXPECT_NE(error_of("a: 1\n---\na: 2\n").find("f.yaml:2: a second YAML document"),
              std::string::npos)
        << error_of("a: 1\n---\na: 2\n");
}

TEST(StrictYaml, NestingAndAliasesAreBounded) {
    std::string deep;
    for (int i = 0; i < 100; ++i) deep += "[";
    for (int i = 0; i < 100; ++i) deep += "]";
    EXPECT_NE(error_of(deep).find("nested deeper than 64"), std::string::npos) << error_of(deep);
    // A billion-laughs tree: 10 aliases of 10 aliases ... (10^7 nodes when walked).
    std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
    for (int i = 1; i < 8; ++i) {
        laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
        for (int j = 0; j < 10; ++j) laughs += (j ? ", *a" : "*a") + std::to_string(i - 1);
        laughs += "]\n";
    }
    EXPECT_NE(error_of(laughs).find("YAML nodes"), std::string::npos) << error_of(laughs);
}

TEST(StrictYaml, QuotedScalarsAreStrings) {
    const auto n = load_yaml_strict("a: \"0.5\"\nb: 0.5\nc: '1'\n", "f.yaml");
    EXPECT_TRUE(yaml_quoted(n["a"]));
    EXPECT_FALSE(yaml_quoted(n["b"]));
    EXPECT_TRUE(yaml_quoted(n["c"]));
}

}  // namespace
}  // namespace swarm
