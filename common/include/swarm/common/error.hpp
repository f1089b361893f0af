#pragma once
// Error types shared by every component. Construction and configuration failures throw; step
// loops return status values instead.

#include <stdexcept>
#include <string>

namespace swarm {

/// Bad user input (scenario file, command line, airframe file). Executables map it to exit code 2.
/// The message names the file, line and field where known, and the allowed range.
class ConfigError : public std::runtime_error {
  public:
    explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

/// A run-time failure that is not the user's input (middleware, I/O). Exit code 1.
class RuntimeError : public std::runtime_error {
  public:
    explicit RuntimeError(const std::string& what) : std::runtime_error(what) {}
};

/// Process exit codes used by every `swarm` subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        ///< run-time failure
inline constexpr int kExitUsage = 2;          ///< bad command line or configuration
inline constexpr int kExitInterrupted = 130;  ///< stopped by SIGINT/SIGTERM

}  // namespace swarm
