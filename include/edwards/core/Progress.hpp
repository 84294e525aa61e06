// A progress line on stderr (step, rate, time left), only when stderr is a terminal.
#pragma once
#include <chrono>
#include <cstdio>
#include <string>

namespace edwards {

/// Prints "label: step k/n (x/s, ETA t s) detail" at most every 0.5 s, on one
/// line rewritten in place. Silent when disabled (--quiet) or when stderr is not a TTY.
class Progress {
public:
    Progress(std::string label, long total, bool enabled);
    ~Progress();
    void update(long step, const std::string& detail = "");
    void finish();
    bool enabled() const { return m_enabled; }
    /// True if stderr is a terminal.
    static bool stderr_is_terminal();

private:
    std::string m_label;
    long m_total;
    bool m_enabled;
    bool m_printed = false;
    std::chrono::steady_clock::time_point m_start, m_last;
};

}  // namespace edwards
