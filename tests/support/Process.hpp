// Test support: start the CLI as a child process, signal it, wait for it (POSIX).
#pragma once
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <fcntl.h>
#include <string>
#include <thread>
#include <vector>

#include "support/ScratchDir.hpp"  // slurp

namespace edwards::test {

/// A child process running `argv` with stdout and stderr sent to `log`.
class Child {
public:
    Child(const std::vector<std::string>& argv, const std::string& log) {
        m_pid = ::fork();
        if (m_pid == 0) {
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd >= 0) {
                ::dup2(fd, 1);
                ::dup2(fd, 2);
            }
            std::vector<char*> args;
            for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
            args.push_back(nullptr);
            ::execv(args[0], args.data());
            ::_exit(127);
        }
    }
    ~Child() {
        if (m_pid > 0 && !m_reaped) {
            ::kill(m_pid, SIGKILL);
            wait();
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    bool started() const { return m_pid > 0; }
    /// After wait(): true if the child called exit (false if a signal ended it).
    bool exited() const { return m_exited; }
    void signal(int sig) const { ::kill(m_pid, sig); }
    /// Wait for the end; the exit code, or 128 + the signal that ended it.
    int wait() {
        int status = 0;
        ::waitpid(m_pid, &status, 0);
        m_reaped = true;
        m_exited = WIFEXITED(status);
        if (WIFEXITED(status)) return WEXITSTATUS(status);
        if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
        return -1;
    }
    /// Poll `ready` every 10 ms for up to `seconds`; true once it holds (false if it never did
    /// or the child ended first).
    template <class Pred>
    bool wait_until(Pred ready, double seconds) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            if (ready()) return true;
            int status = 0;
            if (::waitpid(m_pid, &status, WNOHANG) == m_pid) {
                m_reaped = true;
                return ready();
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return false;
    }

private:
    pid_t m_pid = -1;
    bool m_reaped = false;
    bool m_exited = false;
};

/// Run `argv` to its end with stdout and stderr in `log`; the exit code (128 + signal if killed). The
/// output goes into the test's report (UNSCOPED_INFO), where a failing check shows it.
inline int run_logged(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    Child c(argv, log.string());
    REQUIRE(c.started());
    const int code = c.wait();
    UNSCOPED_INFO("exit " << code << ", output:\n" << slurp(log));
    return code;
}

}  // namespace edwards::test
