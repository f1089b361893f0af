#pragma once
// Strict YAML for configuration files (scenario, sweep, airframe): yaml-cpp accepts a duplicate
// key silently (iteration sees both, lookup the first), takes the first document of several and
// lets any node be a key. Each loader calls these before it reads its schema, so the same rules
// hold for every file. Header-only; the includer links yaml-cpp.

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/common/error.hpp"

namespace swarm {

inline constexpr int kMaxYamlDepth = 64;               ///< nesting of mappings and sequences
inline constexpr std::size_t kMaxYamlNodes = 1000000;  ///< nodes visited (aliases included)

namespace detail {

inline std::string yaml_where(const std::string& source, const YAML::Node& node) {
    const YAML::Mark m = node.Mark();
    return m.is_null() || m.line < 0 ? source + ": "
                                     : source + ":" + std::to_string(m.line + 1) + ": ";
}

inline void check_yaml_node(const YAML::Node& node, const std::string& source, int depth,
                            std::size_t& visited) {
    if (++visited > kMaxYamlNodes) {
        throw ConfigError(detail::yaml_where(source, node) + "more than " +
                          std::to_string(kMaxYamlNodes) + " YAML nodes (alias expansion?)");
    }
    if (depth > kMaxYamlDepth) {
        throw ConfigError(detail::yaml_where(source, node) + "nested deeper than " +
                          std::to_string(kMaxYamlDepth) + " levels");
    }
    if (node.IsMap()) {
        std::map<std::string, int> first_line;
        for (const auto& kv : node) {
            const YAML::Node& key = kv.first;
            if (!key.IsScalar()) {
                throw ConfigError(detail::yaml_where(source, key) +
                                  "a key must be a plain name, not a " +
                                  (key.IsMap()        ? "mapping"
                                   : key.IsSequence() ? "list"
                                                      : "null"));
            }
            const int line = key.Mark().line + 1;
            const auto [it, fresh] = first_line.emplace(key.Scalar(), line);
            if (!fresh) {
                throw ConfigError(detail::yaml_where(source, key) + "duplicate key '" +
                                  key.Scalar() + "' (first at line " + std::to_string(it->second) +
                                  ")");
            }
            check_yaml_node(kv.second, source, depth + 1, visited);
        }
    } else if (node.IsSequence()) {
        for (const auto& el : node) check_yaml_node(el, source, depth + 1, visited);
    }
}

}  // namespace detail

/// Throws ConfigError "SOURCE:LINE: ..." for a duplicate key in any mapping, a key that is not a
/// scalar, nesting deeper than kMaxYamlDepth or more than kMaxYamlNodes nodes.
inline void check_yaml_tree(const YAML::Node& root, const std::string& source) {
    std::size_t visited = 0;
    detail::check_yaml_node(root, source, 0, visited);
}

namespace detail {

/// Counts documents, nothing else (the second pass of load_yaml_strict).
class DocumentCounter final : public YAML::EventHandler {
  public:
    int documents = 0;
    YAML::Mark second;
    void OnDocumentStart(const YAML::Mark& mark) override {
        if (++documents == 2) second = mark;
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
};

}  // namespace detail

/// The one YAML document of `text`, checked by check_yaml_tree. Throws YAML::ParserException on
/// a syntax error (the caller words it) and ConfigError if the text holds several documents.
/// Not YAML::LoadAll: yaml-cpp 0.7 never consumes a stray ',' at the top level (","; "[1],"), so
/// LoadAll returns empty documents forever (found by fuzzing). Documents are counted instead,
/// stopping at the second.
[[nodiscard]] inline YAML::Node load_yaml_strict(const std::string& text,
                                                 const std::string& source) {
    {
        std::istringstream in(text);
        YAML::Parser parser(in);
        detail::DocumentCounter counter;
        while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
        }
        if (counter.documents > 1) {
            const YAML::Mark m = counter.second;
            throw ConfigError(source + ":" + std::to_string(m.line + 1) +
                              ": a second YAML document ('---', or text after the first): a "
                              "configuration file holds exactly one");
        }
    }
    YAML::Node root = YAML::Load(text);
    check_yaml_tree(root, source);
    return root;
}

/// True if a scalar was written in quotes ("0.5", '3'): a string, never a number or a boolean.
[[nodiscard]] inline bool yaml_quoted(const YAML::Node& node) {
    return node.IsScalar() && node.Tag() == "!";
}

}  // namespace swarm
