#pragma once
#include <filesystem>
#include <ostream>

namespace sca::cli {

/// Serve the files of `dir` on 127.0.0.1:port (0: any free port), GET only, printing the URL to
/// `out`, until SIGINT or SIGTERM. @return 0; @throws std::runtime_error when it cannot listen.
int serveDirectory(const std::filesystem::path& dir, int port, std::ostream& out);

}  // namespace sca::cli
