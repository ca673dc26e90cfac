// `sca view --serve`: the written page over HTTP on the loopback interface (cpp-httplib).
// Its own translation unit: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include "tools/view_serve.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>

#include <httplib.h>

namespace sca::cli {
namespace {
namespace fs = std::filesystem;

std::atomic<bool> g_stop_serving{false};
void onStopSignal(int) { g_stop_serving = true; }  // async-signal-safe: a lock-free atomic store

}  // namespace

/// Serve `dir` on 127.0.0.1:port (0: any free port) until SIGINT / SIGTERM: GET of the files
/// in dir only (cpp-httplib's mount point refuses paths leaving it).
int serveDirectory(const fs::path& dir, int port, std::ostream& out) {
  httplib::Server server;
  if (!server.set_mount_point("/", dir.string())) throw std::runtime_error("cannot serve " + dir.string());
  server.set_payload_max_length(4096);
  server.Post(".*", [](const httplib::Request&, httplib::Response& res) { res.status = 405; });
  const int bound = port == 0 ? server.bind_to_any_port("127.0.0.1") : (server.bind_to_port("127.0.0.1", port) ? port : -1);
  if (bound < 0) throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + " (in use?)");
  g_stop_serving = false;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  out << "serving " << dir.string() << " at http://127.0.0.1:" << bound << "/index.html (Ctrl-C stops)" << std::endl;
  std::thread listener([&server] { server.listen_after_bind(); });
  while (!g_stop_serving) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  listener.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  out << "stopped" << std::endl;
  return 0;
}

}  // namespace sca::cli
