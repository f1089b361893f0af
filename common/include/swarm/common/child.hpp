#pragma once
// Starting a child process that cannot outlive its parent: the one way `swarm launch` and
// `swarm sweep` start their children.
//
// The child is in its own process group (a terminal's Ctrl-C reaches only the parent, which
// stops its children in order) and has PR_SET_PDEATHSIG = SIGKILL, so a SIGKILLed parent takes
// every child with it (the kernel sends the signal when the thread that forked exits; both
// callers fork from their main thread). A parent that died between fork() and prctl() is seen
// by getppid() and the child exits at once.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "swarm/common/error.hpp"

namespace swarm {

/// Starts argv[0] (a path) with stdout and stderr to `log_file` (appended, or truncated when
/// `append` is false), stdin from /dev/null. Throws RuntimeError if fork fails. A child that
/// cannot exec exits 127 (its log says why).
inline pid_t spawn_child(const std::vector<std::string>& argv,
                         const std::filesystem::path& log_file, bool append = true) {
    if (argv.empty()) throw RuntimeError("spawn_child: empty command");
    // Everything the child needs is allocated before fork(): after it, in a multi-threaded
    // parent, only async-signal-safe calls.
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::string log_path = log_file.string();
    const int log_flags = O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw RuntimeError("cannot start " + argv[0] + ": fork: " + std::strerror(errno));
    if (pid == 0) {
        ::setpgid(0, 0);
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(127);  // the parent is already gone
        const int fd = ::open(log_path.c_str(), log_flags, 0644);
        if (fd >= 0) {
            ::dup2(fd, STDOUT_FILENO);
            ::dup2(fd, STDERR_FILENO);
            ::close(fd);
        }
        const int null_fd = ::open("/dev/null", O_RDONLY);
        if (null_fd >= 0) {
            ::dup2(null_fd, STDIN_FILENO);
            ::close(null_fd);
        }
        // The parent's handlers do not survive exec, but ignored signals would: reset them.
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        ::signal(SIGPIPE, SIG_DFL);
        ::execv(args[0], args.data());
        static const char kMsg[] = "spawn_child: exec failed\n";
        (void)!::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
        ::_exit(127);
    }
    // Also from the parent's side, so a signal to the group right after fork() finds it.
    ::setpgid(pid, pid);
    return pid;
}

}  // namespace swarm
