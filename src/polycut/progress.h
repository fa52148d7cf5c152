// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Progress on stderr for `polycut`: stage names and elapsed times; when stderr is a terminal the
// running stage is shown on a live line that is replaced by its result.

#ifndef POLYCUT_PROGRESS_H
#define POLYCUT_PROGRESS_H

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include <unistd.h>

namespace polycut {

class Progress
{
  typedef std::chrono::steady_clock Clock;

public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}

  /// announces a stage
  void begin(const std::string& stage)
  {
    stage_start_ = Clock::now();
    if(quiet_)
      return;
    if(tty_)
      std::cerr << "\r\033[K" << stamp(elapsed()) << ' ' << stage << " ..." << std::flush;
  }

  /// a live update of the running stage (terminal only)
  void update(const std::string& stage, const std::string& what)
  {
    if(quiet_ || !tty_)
      return;
    std::cerr << "\r\033[K" << stamp(elapsed()) << ' ' << stage << ": " << what << std::flush;
  }

  /// closes a stage; returns its duration in seconds
  double end(const std::string& stage, const std::string& summary)
  {
    const double d = std::chrono::duration<double>(Clock::now() - stage_start_).count();
    if(!quiet_)
    {
      if(tty_)
        std::cerr << "\r\033[K";
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f s", d);
      std::cerr << stamp(elapsed()) << ' ' << stage << ": " << summary << " (" << buf << ")\n";
    }
    return d;
  }

  /// warnings are printed even with --quiet
  void warning(const std::string& text) const { std::cerr << "polycut: warning: " << text << '\n'; }
  void message(const std::string& text) const
  {
    if(!quiet_)
      std::cerr << text << '\n';
  }
  double total() const { return elapsed(); }

private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  static std::string stamp(double t)
  {
    char buf[32];
    std::snprintf(buf, sizeof buf, "[%7.2fs]", t);
    return buf;
  }

  bool quiet_, tty_;
  Clock::time_point start_, stage_start_;
};

} // namespace polycut

#endif // POLYCUT_PROGRESS_H
