#pragma once

#include <unistd.h>

#include <cstdio>
#include <functional>
#include <iostream>
#include <string>

namespace kolsky::core
{
  /// Runs `work` with the process's stderr (file descriptor 2) sent to a
  /// temporary file, and returns what was written there: the lines a C
  /// library (libjpeg, libpng) prints on its own, which Kolsky reads and
  /// reports in its one line instead. Not for work that runs beside other
  /// threads writing to stderr (the progress line): it is not running while
  /// a specimen is built or a parameter file read.
  inline std::string capture_stderr(const std::function<void()> &work)
  {
    std::cerr.flush();
    std::fflush(stderr);
    std::FILE *sink = std::tmpfile();
    const int saved = sink ? ::dup(2) : -1;
    if (saved < 0 || ::dup2(::fileno(sink), 2) < 0)
      {
        // No temporary file: the library's lines go where they would anyway.
        if (saved >= 0)
          ::close(saved);
        if (sink)
          std::fclose(sink);
        work();
        return {};
      }
    auto restore = [&] {
      std::cerr.flush();
      std::fflush(stderr);
      ::dup2(saved, 2);
      ::close(saved);
    };
    try
      {
        work();
      }
    catch (...)
      {
        restore();
        std::fclose(sink);
        throw;
      }
    restore();
    std::string text;
    std::rewind(sink);
    char buffer[512];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, sink)) > 0;)
      text.append(buffer, n);
    std::fclose(sink);
    return text;
  }
} // namespace kolsky::core
