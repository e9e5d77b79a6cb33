#include "pbdvr/viewer/server.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/scene/scene.h"

extern char** environ;

namespace pbdvr::viewer {
namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

std::string RandomToken() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!in.read(reinterpret_cast<char*>(bytes), sizeof(bytes))) {
    Fail("cannot read /dev/urandom for the viewer's access token");
  }
  std::string hex;
  for (unsigned char b : bytes) hex += fmt::format("{:02x}", b);
  return hex;
}

std::string FindBundleDir() {
  std::vector<fs::path> tried;
  if (const char* env = std::getenv("PBDVR_VIEWER_DIR"); env && *env) {
    tried.emplace_back(env);
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) tried.push_back(exe.parent_path().parent_path() / "share" / "pbdvr" / "viewer");
  }
  for (const auto& d : tried) {
    if (fs::is_regular_file(d / "index.html") && fs::is_regular_file(d / "viewer.js"))
      return d.string();
  }
  Fail(
      "the viewer page is not built ({} has no index.html and viewer.js): run `cmake --build "
      "build --target pbdvr_viewer_web` (needs npm), or set PBDVR_VIEWER_DIR to a folder that "
      "has them",
      tried.empty() ? std::string("no bundle folder") : tried.front().string());
}

Bundle ReadBundle(const std::string& dir) {
  return {ReadRegularFile((fs::path(dir) / "index.html").string(), "the viewer page"),
          ReadRegularFile((fs::path(dir) / "viewer.js").string(), "the viewer script")};
}

// ---- the editor's save and check

Json CheckCurve(const EditTarget& target, const Json& curve_json) {
  const nurbs::Curve curve = nurbs::CurveFromJson(curve_json, "edited curve");
  const robot::RobotModel model = robot::LoadRobotModel(target.robot);
  std::optional<scene::Scene> sc;
  if (!target.scene_path.empty()) sc = scene::ReadScene(target.scene_path);
  // The same path as `pbdvr trajectory CURVE --robot R [--scene S]`: waypoints at the
  // trajectory options' speed, followed by IK with the tool down.
  const traj::RobotTrajectory t = traj::ExportTrajectory(target.trajectory, curve);
  std::vector<robot::TimedPose> poses;
  for (const auto& w : t.waypoints) poses.push_back({w.t_s, w.position_m, std::nullopt});
  const auto sim = robot::SimulateTrajectory(target.simulate, model, poses, sc ? &*sc : nullptr);
  Json failed = Json::array();
  for (const auto& s : sim.steps) {
    if (s.passed()) continue;
    const auto& p = poses[s.index].position_m;
    failed.push_back({{"index", s.index},
                      {"t_s", s.t_s},
                      {"problem", s.problem},
                      {"position_m", {p.x(), p.y(), p.z()}}});
  }
  return {{"robot", model.name},
          {"passed", sim.passed},
          {"summary", sim.summary},
          {"failing_step", sim.failing_step},
          {"failed_waypoints", failed}};
}

Json SaveCurve(const EditTarget& target, const std::string& body, int* status) {
  nurbs::Curve curve;
  try {
    const Json j = Json::parse(body);
    curve = nurbs::CurveFromJson(j, "posted curve");
  } catch (const Json::exception& e) {
    *status = 400;
    return {{"error", fmt::format("posted curve: not valid JSON ({})", e.what())}};
  } catch (const Error& e) {
    *status = 400;
    return {{"error", e.what()}};
  }
  // The writer of `pbdvr nurbs edit`, atomic (temporary + rename): the CLI and the editor agree
  // on every byte.
  nurbs::WriteCurveJson(target.curve_path, curve);
  *status = 200;
  Json reply = {{"saved", true},
                {"file", fs::path(target.curve_path).filename().string()},
                {"control_points", curve.num_control_points()}};
  if (!target.robot.empty()) {
    try {
      reply["check"] = CheckCurve(target, nurbs::CurveToJson(curve));
    } catch (const Error& e) {
      reply["check"] = {
          {"passed", false}, {"summary", e.what()}, {"failed_waypoints", Json::array()}};
    }
  }
  return reply;
}

// ---- HTTP

namespace {

struct Target {
  std::string path, token;
  bool valid = true;
};

// Splits "/scene.json?token=abc" into path and token. Anything but an origin-form target
// ("/..."), and any "..", backslash or "//" in the path, is invalid (404).
Target ParseTarget(std::string_view t) {
  Target out;
  const size_t q = t.find('?');
  out.path = std::string(t.substr(0, q));
  if (out.path.empty() || out.path[0] != '/' || out.path.find("..") != std::string::npos ||
      out.path.find('\\') != std::string::npos || out.path.find("//") != std::string::npos ||
      out.path.find('%') != std::string::npos) {
    out.valid = false;
  }
  if (q != std::string_view::npos) {
    std::string_view query = t.substr(q + 1);
    while (!query.empty()) {
      const size_t amp = query.find('&');
      const std::string_view kv = query.substr(0, amp);
      if (kv.rfind("token=", 0) == 0) out.token = std::string(kv.substr(6));
      if (amp == std::string_view::npos) break;
      query = query.substr(amp + 1);
    }
  }
  return out;
}

bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || a.empty()) return false;
  unsigned char diff = 0;  // constant time: no early exit on the first differing byte
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

Response Reply(const Request& req, http::status status, std::string type, std::string body) {
  Response res{status, req.version()};
  res.set(http::field::server, "pbdvr-viewer");
  res.set(http::field::content_type, type);
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

Response Text(const Request& req, http::status status, const std::string& line) {
  return Reply(req, status, "text/plain; charset=utf-8", line + "\n");
}

}  // namespace

namespace {
class LiveSession;
}

struct ViewerServer::Impl {
  ServerOptions options;
  Bundle bundle;
  std::string scene_text;
  std::optional<EditTarget> edit;
  std::mutex edit_mutex;  // one save at a time
  std::function<Json()> rebuild;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::thread thread;
  int port = 0;
  std::atomic<bool> running{false};
  mutable std::mutex live_mutex;  // sessions and stats
  std::vector<std::weak_ptr<LiveSession>> sessions;
  LiveStats stats;

  Response Handle(const Request& req);
  bool Authorised(const Request& req, const Target& t) const;
  void AddSession(const std::shared_ptr<LiveSession>& s);
  void RemoveSession(const LiveSession* s);
  void NoteAck(const std::string& text);
  Response HandleSave(const Request& req);
  void Accept();
};

namespace {

// One page on /live: writes one message at a time; a frame not yet written is replaced by a
// newer one, other messages wait in a bounded queue (written first).
class LiveSession : public std::enable_shared_from_this<LiveSession> {
 public:
  LiveSession(beast::tcp_stream stream, ViewerServer::Impl* server)
      : ws_(std::move(stream)), server_(server) {}
  void Run(Request req) {
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "pbdvr-viewer"); }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->server_->AddSession(self);
      self->ReadLoop();
      self->Flush();
    });
  }
  // On the session's executor.
  void Send(const std::shared_ptr<const std::string>& message, bool is_frame) {
    if (!open_) return;
    if (is_frame) {
      frame_ = message;
    } else {
      if (queue_.size() >= 1000) queue_.pop_front();
      queue_.push_back(message);
    }
    Flush();
  }
  auto executor() { return ws_.get_executor(); }

 private:
  void Flush() {
    if (writing_ || !open_) return;
    if (!queue_.empty()) {
      current_ = std::move(queue_.front());
      queue_.pop_front();
    } else if (frame_) {
      current_ = std::move(frame_);
      frame_.reset();
    } else {
      return;
    }
    writing_ = true;
    ws_.text(true);
    ws_.async_write(asio::buffer(*current_),
                    [self = shared_from_this()](beast::error_code ec, size_t) {
                      self->writing_ = false;
                      self->current_.reset();
                      if (ec) return self->Closed();
                      self->Flush();
                    });
  }
  void ReadLoop() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) {
      if (ec) return self->Closed();
      self->server_->NoteAck(beast::buffers_to_string(self->buffer_.data()));
      self->buffer_.consume(self->buffer_.size());
      self->ReadLoop();
    });
  }
  void Closed() {
    if (!open_) return;
    open_ = false;
    queue_.clear();
    frame_.reset();
    server_->RemoveSession(this);
  }

  websocket::stream<beast::tcp_stream> ws_;
  ViewerServer::Impl* server_;
  beast::flat_buffer buffer_;
  bool open_ = false, writing_ = false;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::shared_ptr<const std::string> frame_, current_;
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, ViewerServer::Impl* server)
      : stream_(std::move(socket)), server_(server) {}
  void Read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(
        stream_, buffer_, req_,
        [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
  }

 private:
  void OnRead(beast::error_code ec) {
    if (ec) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    if (websocket::is_upgrade(req_)) {
      const Target t = ParseTarget(std::string_view(req_.target().data(), req_.target().size()));
      if (t.valid && t.path == "/live" && server_->options.live && server_->Authorised(req_, t)) {
        std::make_shared<LiveSession>(std::move(stream_), server_)->Run(std::move(req_));
        return;
      }
    }
    auto res = std::make_shared<Response>(server_->Handle(req_));
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code ec, size_t) {
                        if (ec || res->need_eof()) {
                          beast::error_code ignored;
                          self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
                          return;
                        }
                        self->Read();
                      });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  Request req_;
  ViewerServer::Impl* server_;
};

}  // namespace

Response ViewerServer::Impl::HandleSave(const Request& req) {
  if (!edit) return Text(req, http::status::not_found, "not found");
  if (req.method() != http::verb::post)
    return Text(req, http::status::method_not_allowed, "POST only");
  int status = 500;
  Json reply;
  try {
    const std::lock_guard lock(edit_mutex);
    reply = SaveCurve(*edit, req.body(), &status);
    if (status == 200 && rebuild) {
      try {
        scene_text = rebuild().dump();
      } catch (const std::exception& e) {
        reply["warning"] = fmt::format("scene.json not updated: {}", e.what());
      }
    }
  } catch (const std::exception& e) {
    status = 500;
    reply = {{"error", e.what()}};
  }
  return Reply(req, static_cast<http::status>(status), "application/json", reply.dump());
}

Response ViewerServer::Impl::Handle(const Request& req) {
  const Target t = ParseTarget(std::string_view(req.target().data(), req.target().size()));
  if (!t.valid) return Text(req, http::status::not_found, "not found");
  const bool get = req.method() == http::verb::get || req.method() == http::verb::head;
  // The token comes in the query (?token=) or, from the page's save, an X-Pbdvr-Token header.
  const bool authorised = Authorised(req, t);
  if (t.path == "/live") {
    if (!options.live) return Text(req, http::status::not_found, "not found");
    if (!authorised) return Text(req, http::status::forbidden, "forbidden: missing or wrong token");
    return Text(req, http::status::bad_request, "WebSocket only (Upgrade: websocket)");
  }
  if (t.path == "/api/curve") {
    if (!authorised) return Text(req, http::status::forbidden, "forbidden: missing or wrong token");
    return HandleSave(req);
  }
  const bool page = t.path == "/" || t.path == "/index.html";
  if (!page && t.path != "/viewer.js" && t.path != "/scene.json") {
    return Text(req, http::status::not_found, "not found");
  }
  if (!get) return Text(req, http::status::method_not_allowed, "GET only");
  if (page) return Reply(req, http::status::ok, "text/html; charset=utf-8", bundle.index_html);
  if (t.path == "/viewer.js") {
    return Reply(req, http::status::ok, "text/javascript; charset=utf-8", bundle.viewer_js);
  }
  if (!authorised) return Text(req, http::status::forbidden, "forbidden: missing or wrong token");
  return Reply(req, http::status::ok, "application/json", scene_text);
}

bool ViewerServer::Impl::Authorised(const Request& req, const Target& t) const {
  const auto header = req.find("X-Pbdvr-Token");
  const std::string header_token =
      header == req.end() ? std::string()
                          : std::string(header->value().data(), header->value().size());
  return SameToken(t.token, options.token) || SameToken(header_token, options.token);
}

void ViewerServer::Impl::AddSession(const std::shared_ptr<LiveSession>& s) {
  const std::lock_guard lock(live_mutex);
  sessions.push_back(s);
  ++stats.connections;
  stats.clients = static_cast<int>(sessions.size());
}

void ViewerServer::Impl::RemoveSession(const LiveSession* s) {
  const std::lock_guard lock(live_mutex);
  std::erase_if(sessions, [s](const std::weak_ptr<LiveSession>& w) {
    const auto p = w.lock();
    return !p || p.get() == s;
  });
  stats.clients = static_cast<int>(sessions.size());
}

// {"type": "ack", "seq", "arrival_unix_ms", "drawn_unix_ms"}; anything else is ignored (the
// page never changes the recording).
void ViewerServer::Impl::NoteAck(const std::string& text) {
  const Json j = Json::parse(text, nullptr, false);
  if (!j.is_object() || j.value("type", "") != "ack") return;
  const auto a = j.find("arrival_unix_ms"), d = j.find("drawn_unix_ms");
  if (a == j.end() || d == j.end() || !a->is_number() || !d->is_number()) return;
  const double ms = d->get<double>() - a->get<double>();
  if (!std::isfinite(ms)) return;
  const std::lock_guard lock(live_mutex);
  ++stats.acks;
  if (stats.latency_ms.size() >= 100000) stats.latency_ms.erase(stats.latency_ms.begin());
  stats.latency_ms.push_back(ms);
}

double LiveStats::Median() const {
  if (latency_ms.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v = latency_ms;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double LiveStats::Max() const {
  if (latency_ms.empty()) return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(latency_ms.begin(), latency_ms.end());
}

void ViewerServer::Broadcast(const std::string& message, bool is_frame) {
  auto text = std::make_shared<const std::string>(message);
  const std::lock_guard lock(impl_->live_mutex);
  for (const auto& w : impl_->sessions) {
    if (auto s = w.lock()) {
      asio::post(s->executor(), [s, text, is_frame] { s->Send(text, is_frame); });
    }
  }
}

LiveStats ViewerServer::live_stats() const {
  const std::lock_guard lock(impl_->live_mutex);
  return impl_->stats;
}

void ViewerServer::Impl::Accept() {
  acceptor.async_accept(asio::make_strand(io), [this](beast::error_code ec, tcp::socket socket) {
    if (!running) return;
    if (!ec) std::make_shared<Connection>(std::move(socket), this)->Read();
    Accept();
  });
}

ViewerServer::ViewerServer(ServerOptions options, Bundle bundle, Json document,
                           std::optional<EditTarget> edit)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  if (impl_->options.token.empty()) impl_->options.token = RandomToken();
  impl_->bundle = std::move(bundle);
  impl_->edit = std::move(edit);
  impl_->scene_text = document.dump();
}

ViewerServer::~ViewerServer() { Stop(); }

void ViewerServer::SetDocumentRebuilder(std::function<Json()> rebuild) {
  const std::lock_guard lock(impl_->edit_mutex);  // saves read it under this lock
  impl_->rebuild = std::move(rebuild);
}

void ViewerServer::Start() {
  auto& im = *impl_;
  beast::error_code ec;
  const auto address = asio::ip::make_address(im.options.host, ec);
  if (ec) Fail("--host {}: not an IP address", im.options.host);
  if (im.options.port < 0 || im.options.port > 65535)
    Fail("--port {}: out of range", im.options.port);
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(im.options.port));
  im.acceptor.open(endpoint.protocol(), ec);
  if (!ec) im.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) im.acceptor.bind(endpoint, ec);
  if (!ec) im.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) Fail("cannot listen on {}:{}: {}", im.options.host, im.options.port, ec.message());
  im.port = im.acceptor.local_endpoint().port();
  im.running = true;
  im.Accept();
  im.thread = std::thread([&im] { im.io.run(); });
}

void ViewerServer::WaitForSignal() {
  asio::io_context signals_io;
  asio::signal_set signals(signals_io, SIGINT, SIGTERM);
  signals.async_wait([](beast::error_code, int) {});
  signals_io.run();
  Stop();
}

void ViewerServer::Stop() {
  auto& im = *impl_;
  if (!im.running.exchange(false)) return;
  asio::post(im.io, [&im] {
    beast::error_code ignored;
    im.acceptor.close(ignored);
  });
  im.io.stop();
  if (im.thread.joinable()) im.thread.join();
}

int ViewerServer::port() const { return impl_->port; }
const std::string& ViewerServer::token() const { return impl_->options.token; }

std::string ViewerServer::url() const {
  const std::string& h = impl_->options.host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return fmt::format("http://{}:{}/?token={}", host, impl_->port, impl_->options.token);
}

void TryOpenBrowser(const std::string& url) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::string prog = "xdg-open";
  char* argv[] = {prog.data(), const_cast<char*>(url.c_str()), nullptr};
  pid_t pid = 0;
  // xdg-open returns once the browser is launched; the child is reaped without blocking later
  // (a missing xdg-open just fails to spawn).
  if (posix_spawnp(&pid, "xdg-open", &actions, nullptr, argv, environ) == 0) {
    std::thread([pid] {
      int status = 0;
      waitpid(pid, &status, 0);
    }).detach();
  }
  posix_spawn_file_actions_destroy(&actions);
}

}  // namespace pbdvr::viewer
