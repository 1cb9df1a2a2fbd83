#include "experiments/twin/web/web_view.hpp"

#include "experiments/twin/session.hpp"
#include "experiments/twin/web/http_server.hpp"
#include "experiments/twin/web/page_files.hpp"
#include "experiments/twin/web/web_json.hpp"
#include "sim/io/text_io.hpp"

#include <httplib.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

namespace armtwin::experiments::twin {

namespace {
using nlohmann::json;
using namespace web_json;
using web_detail::steady_ns;

// Points a viewer gets when it does not say (the page asks for what it needs).
constexpr std::size_t kDefaultPoints = 1000;

// A non-negative decimal integer and nothing else (no sign, spaces or trailing text).
bool parse_u64(const std::string& s, uint64_t& out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

// The page (index.html) with its title; its own scripts, by name, served beside Debian's.
std::string page_with_title(const std::string& title) {
  std::string page;
  for (std::size_t i = 0; i < web_detail::kPageFileCount; ++i)
    if (std::string_view(web_detail::kPageFiles[i].name) == "index.html")
      page = web_detail::kPageFiles[i].text;
  const std::string key = "{{title}}", value = sim::io::markup_escaped(title);
  for (std::size_t at = page.find(key); at != std::string::npos; at = page.find(key, at + value.size()))
    page.replace(at, key.size(), value);
  return page;
}

std::map<std::string, std::string> page_scripts() {
  std::map<std::string, std::string> scripts;
  for (std::size_t i = 0; i < web_detail::kPageFileCount; ++i) {
    const std::string name = web_detail::kPageFiles[i].name;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".js") == 0)
      scripts[name] = web_detail::kPageFiles[i].text;
  }
  return scripts;
}

void send_json(httplib::Response& res, const json& body) {
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  send_json(res, json{{"error", message}});
}
}  // namespace

struct WebView::Impl {
  Impl(const LiveFeed& f, WebViewParams p)
      : feed(f),
        params(std::move(p)),
        page(page_with_title(params.title)),
        scripts(page_scripts()),
        server(params) {}

  void add_routes();
  void points(const httplib::Request& req, httplib::Response& res) const;
  void events(const httplib::Request& req, httplib::Response& res);
  json status_json() const;
  void load_assets();

  // One event stream's position: the next point index to send and when the status last went.
  struct Stream {
    uint64_t next = 0;
    int64_t status_due_ns = 0;
    int64_t last_write_ns = 0;
  };
  bool stream_step(Stream& st, httplib::DataSink& sink);

  const LiveFeed& feed;
  const WebViewParams params;
  const std::string page;
  std::map<std::string, std::string> scripts;  // by URL name: the page's, and Debian's read at start()
  std::string arm;                             // /api/arm.json, made at start()
  std::atomic<int> streams{0};
  std::mutex stop_mu;
  std::condition_variable stop_cv;
  std::atomic<bool> stopping{false};
  web_detail::HttpServer server;
};

void WebView::Impl::add_routes() {
  httplib::Server& http = server.routes();
  http.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(page, "text/html; charset=utf-8");
  });

  http.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, status_json());
  });

  http.Get("/api/arm.json", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(arm, "application/json");
  });

  // The scripts: the page's own, and Debian's as read at start().
  http.Get(R"(/js/([A-Za-z.]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto it = scripts.find(req.matches[1].str());
    if (it == scripts.end()) {
      send_error(res, 404, "no script " + req.path);
      return;
    }
    res.set_content(it->second, "text/javascript; charset=utf-8");
  });

  http.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    events(req, res);
  });

  http.Get("/api/points", [this](const httplib::Request& req, httplib::Response& res) {
    points(req, res);
  });

  http.Get("/api/image", [this](const httplib::Request&, httplib::Response& res) {
    const LiveImage image = feed.image();
    send_json(res, json{{"id", image.id},
                        {"sample_index", image.sample_index},
                        {"bytes", image.png ? image.png->size() : 0}});
  });

  http.Get("/api/arm.png", [this](const httplib::Request&, httplib::Response& res) {
    // A shared_ptr copy under the feed's lock; the bytes are immutable and sent after it.
    const LiveImage image = feed.image();
    if (image.id == 0 || !image.png) {
      send_error(res, 404, "no arm image published yet");
      return;
    }
    res.set_header("X-Image-Id", std::to_string(image.id));
    res.set_header("X-Sample-Index", std::to_string(image.sample_index));
    res.set_content(reinterpret_cast<const char*>(image.png->data()), image.png->size(),
                    "image/png");
  });

  // Unknown paths and wrong methods get a body that says so, not an empty page.
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.empty())
      send_error(res, res.status, std::to_string(res.status) + " for " + req.method + " " + req.path);
  });
  http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        send_error(res, 500, what);
      });
}

json WebView::Impl::status_json() const {
  const LiveStatus s = feed.status();
  const LiveImage image = feed.image();
  LivePoint latest;
  const bool have_latest = feed.latest(latest);
  return json{{"title", params.title},
              {"source", s.source},
              {"running", s.running},
              {"rate_hz", rounded(s.rate_hz, 1e3)},
              {"images", s.images},
              {"image",
               {{"id", image.id},
                {"sample_index", image.sample_index},
                {"bytes", image.png ? image.png->size() : 0}}},
              {"latest_index", have_latest ? json(latest.index) : json(nullptr)},
              {"latest_t_s", have_latest ? json(rounded(latest.t_s, 1e6)) : json(nullptr)},
              {"capacity", feed.capacity()},
              {"max_points_per_response", kMaxPointsPerResponse},
              {"frame_age_s", s.frame_age_s ? json(rounded(*s.frame_age_s, 1e3)) : json(nullptr)},
              {"counters", counters_json(s.counters)},
              {"delivery", delivery_json(s.delivery)},
              {"align_heading", s.align_heading},
              {"heading_alignment_deg", s.heading_alignment_deg
                                            ? json(rounded(*s.heading_alignment_deg, 1e6))
                                            : json(nullptr)},
              {"node_status", s.counters.accepted > 0 ? node_status_json(s.counters)
                                                       : json(nullptr)},  // stats.json's
              {"server", server_json(server.counters())}};
}

void WebView::Impl::load_assets() {
  for (const Script& sc : kScripts) {
    const std::string path = params.javascript_dir + "/" + sc.file;
    std::string text = sim::io::read_whole_file(path).value_or("");
    if (text.empty())
      throw std::runtime_error("web view: cannot read " + path + " (Debian's " + sc.package +
                               " package installs it: apt-get install " + sc.package +
                               "), or run without the live view (--no-http)");
    scripts[sc.url_name] = std::move(text);
  }
  arm = arm_json(params.arm_urdf_path, params.upper_arm_mount, params.forearm_mount).dump();
}

// /api/events?after=N (or the Last-Event-ID header an EventSource sends when it reconnects): a
// Server-Sent Events stream. "points" events carry what /api/points does for the points after
// the last one sent (at first: every point held, or those after N, oldest first, in pieces of
// at most kMaxPointsPerResponse), each with
// its last index as the event id; "status" events what /api/status does, every status_period_ms;
// a comment line keeps an idle stream open; "end" when the server stops.
void WebView::Impl::events(const httplib::Request& req, httplib::Response& res) {
  auto st = std::make_shared<Stream>();
  const std::string from = req.has_header("Last-Event-ID") ? req.get_header_value("Last-Event-ID")
                                                           : req.get_param_value("after");
  uint64_t after = 0;
  if (!from.empty() && (!parse_u64(from, after) || after == UINT64_MAX)) {
    send_error(res, 400, "after: expected a non-negative integer (a point index), got '" + from +
                             "'");
    return;
  }
  st->next = from.empty() ? 0 : after + 1;
  if (streams.fetch_add(1) >= std::max(1, params.max_streams)) {
    --streams;
    send_error(res, 503, "too many live event streams (" + std::to_string(params.max_streams) +
                             "); close another view");
    return;
  }
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, st](std::size_t, httplib::DataSink& sink) { return stream_step(*st, sink); },
      [this](bool) { --streams; });
}

bool WebView::Impl::stream_step(Stream& st, httplib::DataSink& sink) {
  const auto send = [&](const std::string& text) {
    st.last_write_ns = steady_ns();
    return sink.write(text.data(), text.size());
  };
  if (stopping) {
    send("event: end\ndata: {}\n\n");
    sink.done();
    return true;
  }
  // Oldest first: a fresh viewer gets everything held, in order, however much that is.
  const std::vector<LivePoint> pts = feed.points_from(st.next, kMaxPointsPerResponse);
  const int64_t now = steady_ns();
  std::string out;
  if (st.status_due_ns == 0) out += "retry: 1000\n\n";
  if (now >= st.status_due_ns) {
    out += "event: status\ndata: " + status_json().dump() + "\n\n";
    st.status_due_ns = now + int64_t{std::max(1, params.status_period_ms)} * 1'000'000;
  }
  if (!pts.empty()) {
    st.next = pts.back().index + 1;
    out += "id: " + std::to_string(pts.back().index) + "\nevent: points\ndata: " +
           points_json(pts).dump() + "\n\n";
  }
  // An idle stream still writes now and then: a viewer gone is found by the failed write.
  if (out.empty() && now - st.last_write_ns > 10'000'000'000) out = ": idle\n\n";
  if (!out.empty() && !send(out)) return false;
  // A full piece: more are waiting, send them at once.
  if (pts.size() == kMaxPointsPerResponse) return true;
  std::unique_lock<std::mutex> lock(stop_mu);
  stop_cv.wait_for(lock, std::chrono::milliseconds(std::max(1, params.stream_period_ms)),
                   [this] { return stopping.load(); });
  return true;
}

// /api/points?after=N&max=M: the points with index > N (all held when after is absent), oldest
// first, at most min(M, kMaxPointsPerResponse) of them, the newest ones.
void WebView::Impl::points(const httplib::Request& req, httplib::Response& res) const {
  uint64_t after = UINT64_MAX;
  uint64_t max = kDefaultPoints;
  if (req.has_param("after") && !parse_u64(req.get_param_value("after"), after)) {
    send_error(res, 400, "after: expected a non-negative integer (a point index), got '" +
                             req.get_param_value("after") + "'");
    return;
  }
  if (req.has_param("max") && (!parse_u64(req.get_param_value("max"), max) || max == 0)) {
    send_error(res, 400, "max: expected a positive integer (points per response, at most " +
                             std::to_string(kMaxPointsPerResponse) + "), got '" +
                             req.get_param_value("max") + "'");
    return;
  }
  if (max > kMaxPointsPerResponse) max = kMaxPointsPerResponse;
  // The one locked step: a copy of at most kMaxPointsPerResponse points.
  const std::vector<LivePoint> pts = feed.points_after(after, static_cast<std::size_t>(max));
  json body = points_json(pts);
  body["after"] = req.has_param("after") ? json(after) : json(nullptr);
  send_json(res, body);
}

WebView::WebView(const LiveFeed& feed, WebViewParams params)
    : impl_(std::make_unique<Impl>(feed, std::move(params))) {
  impl_->add_routes();
}

WebView::~WebView() { stop(); }

void WebView::start() {
  Impl& m = *impl_;
  if (m.server.started()) throw std::logic_error("web view: start() called twice");
  m.load_assets();
  m.server.start();
}

void WebView::stop() {
  Impl& m = *impl_;
  if (!m.server.serving()) return;
  {
    std::lock_guard<std::mutex> lock(m.stop_mu);
    m.stopping = true;  // event streams send "end" and finish
  }
  m.stop_cv.notify_all();
  // The streams' "end" goes out before the server stops (after that httplib no longer calls
  // them); one whose viewer stopped reading is left to the write time-out.
  for (int i = 0; i < 200 && m.streams > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  m.server.stop();
}

WebViewCounters WebView::counters() const { return impl_->server.counters(); }

bool WebView::running() const { return impl_->server.running(); }

int WebView::port() const { return impl_->server.port(); }

std::string WebView::url() const {
  return "http://" + web_detail::host_port(impl_->params.host, impl_->server.port()) + "/";
}

}  // namespace armtwin::experiments::twin
