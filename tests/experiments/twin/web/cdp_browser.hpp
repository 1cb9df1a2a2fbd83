// Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe: the
// browser reads NUL-terminated JSON commands on fd 3 and writes answers and events on fd 4). A
// page that keeps an event stream open never lets --virtual-time-budget run out, and --dump-dom
// cannot wait for a condition; over the protocol the test waits for what it needs (with
// generous time-outs, never a fixed sleep), reads the page's own state, collects every console
// message and uncaught exception, and takes screenshots.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace armtwin::experiments::twin::webtest {

inline std::string chromium_binary() {
  const char* env = std::getenv("ARMTWIN_CHROMIUM");
  return env && *env ? env : "/usr/bin/chromium";
}

inline std::vector<uint8_t> base64_decode(const std::string& in) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (const char c : in) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding, line breaks
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

class CdpBrowser {
 public:
  struct Message {
    std::string level;  // "error", "warning", "log", ...
    std::string text;
  };

  // Starts Chromium (profile and log under dir) with one page target attached.
  CdpBrowser(const std::filesystem::path& dir, int width, int height) {
    int to_browser[2], from_browser[2];
    if (::pipe2(to_browser, O_CLOEXEC) != 0 || ::pipe2(from_browser, O_CLOEXEC) != 0)
      throw std::runtime_error("pipe2 failed");
    const std::string profile = "--user-data-dir=" + (dir / "profile").string();
    const std::string size = "--window-size=" + std::to_string(width) + "," + std::to_string(height);
    const std::string log = (dir / "chromium.log").string();
    const std::string bin = chromium_binary();
    // Everything the child needs is built here: after fork() in a process with other threads
    // the child may only call async-signal-safe functions (an allocation there can deadlock on
    // a lock another thread held at the fork, as ASan's allocator did).
    std::vector<std::string> args = {bin,
                                      "--headless=new",
                                      "--no-sandbox",
                                      "--disable-gpu",
                                      "--disable-dev-shm-usage",
                                      "--no-first-run",
                                      "--no-default-browser-check",
                                      "--disable-extensions",
                                      "--hide-scrollbars",
                                      "--mute-audio",
                                      "--remote-debugging-pipe",
                                      profile,
                                      size,
                                      "about:blank"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::setpgid(0, 0);  // its own group: the zygote and renderers go with it
      // Through descriptors above 4 first: a pipe end that is already 3 or 4 would otherwise be
      // overwritten, or keep its close-on-exec flag.
      const int r = ::fcntl(to_browser[0], F_DUPFD, 10), w = ::fcntl(from_browser[1], F_DUPFD, 10);
      ::dup2(r, 3);
      ::dup2(w, 4);
      const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (err >= 0) ::dup2(err, 2);
      const int null = ::open("/dev/null", O_RDWR);
      if (null >= 0) ::dup2(null, 1);
      ::execv(bin.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(to_browser[0]);
    ::close(from_browser[1]);
    out_ = to_browser[1];
    in_ = from_browser[0];
    const nlohmann::json t = command("Target.createTarget", {{"url", "about:blank"}}, "");
    const std::string target = t.at("targetId");
    session_ = command("Target.attachToTarget", {{"targetId", target}, {"flatten", true}}, "")
                   .at("sessionId");
    for (const char* domain : {"Runtime.enable", "Log.enable", "Page.enable"})
      command(domain, nlohmann::json::object());
    // The page gets the whole window: --window-size alone leaves room for a browser frame.
    command("Emulation.setDeviceMetricsOverride",
            {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
  }

  ~CdpBrowser() {
    if (pid_ <= 0) return;
    try {
      send("Browser.close", nlohmann::json::object(), "");
    } catch (...) {
    }
    // A browser that does not close within 10 s is killed with its group.
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (pid_ > 0) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(out_);
    ::close(in_);
  }
  CdpBrowser(const CdpBrowser&) = delete;
  CdpBrowser& operator=(const CdpBrowser&) = delete;

  // A command to the page (session empty: to the browser); its result, or throws with its error.
  nlohmann::json command(const std::string& method, const nlohmann::json& params,
                         const std::string& session = "\x01", double timeout_s = 60.0) {
    const int id = send(method, params, session == "\x01" ? session_ : session);
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    for (;;) {
      nlohmann::json m = next(deadline, method);
      if (m.contains("id") && m["id"] == id) {
        if (m.contains("error")) throw std::runtime_error(method + ": " + m["error"].dump());
        return m.value("result", nlohmann::json::object());
      }
    }
  }

  void navigate(const std::string& url) { command("Page.navigate", {{"url", url}}); }

  // The value of a JavaScript expression in the page (JSON-serialisable values only).
  nlohmann::json evaluate(const std::string& expression) {
    const nlohmann::json r =
        command("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
    if (r.contains("exceptionDetails"))
      throw std::runtime_error("evaluate " + expression + ": " + r["exceptionDetails"].dump());
    return r.at("result").value("value", nlohmann::json());
  }

  // Polls the expression every 100 ms until it is true; false after timeout_s.
  bool wait_for(const std::string& expression, double timeout_s = 45.0) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    while (std::chrono::steady_clock::now() < deadline) {
      if (evaluate("!!(" + expression + ")") == true) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  // A PNG of the page's viewport.
  std::vector<uint8_t> screenshot() {
    return base64_decode(command("Page.captureScreenshot", {{"format", "png"}}).at("data"));
  }

  // Console messages of every level, uncaught exceptions (level "exception") and browser log
  // entries (network failures among them), in order.
  const std::vector<Message>& messages() {
    drain();
    return messages_;
  }
  std::vector<Message> errors() {
    std::vector<Message> out;
    for (const Message& m : messages())
      if (m.level == "error" || m.level == "exception" || m.level == "assert") out.push_back(m);
    return out;
  }

 private:
  int send(const std::string& method, const nlohmann::json& params, const std::string& session) {
    nlohmann::json m = {{"id", ++last_id_}, {"method", method}, {"params", params}};
    if (!session.empty()) m["sessionId"] = session;
    const std::string text = m.dump() + std::string(1, '\0');
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t w = ::write(out_, text.data() + done, text.size() - done);
      if (w <= 0) throw std::runtime_error("chromium: cannot write " + method + " to its pipe");
      done += static_cast<std::size_t>(w);
    }
    return last_id_;
  }

  // The next message, recording events on the way; throws at the deadline or end of pipe.
  nlohmann::json next(std::chrono::steady_clock::time_point deadline, const std::string& what) {
    for (;;) {
      const std::size_t nul = buffer_.find('\0');
      if (nul != std::string::npos) {
        nlohmann::json m = nlohmann::json::parse(buffer_.substr(0, nul));
        buffer_.erase(0, nul + 1);
        record(m);
        return m;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) throw std::runtime_error("chromium: no answer to " + what + " in time");
      pollfd p{in_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::read(in_, buf, sizeof buf);
      if (n <= 0) throw std::runtime_error("chromium: its pipe closed waiting for " + what);
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }

  // Whatever has arrived, without waiting.
  void drain() {
    for (;;) {
      pollfd p{in_, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) break;
      char buf[65536];
      const ssize_t n = ::read(in_, buf, sizeof buf);
      if (n <= 0) break;
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
    for (std::size_t nul; (nul = buffer_.find('\0')) != std::string::npos;) {
      record(nlohmann::json::parse(buffer_.substr(0, nul)));
      buffer_.erase(0, nul + 1);
    }
  }

  void record(const nlohmann::json& m) {
    if (!m.contains("method")) return;
    const std::string method = m["method"];
    const nlohmann::json& p = m["params"];
    if (method == "Runtime.consoleAPICalled") {
      std::string text;
      for (const auto& a : p["args"])
        text += (text.empty() ? "" : " ") +
                (a.contains("value") ? (a["value"].is_string() ? a["value"].get<std::string>()
                                                               : a["value"].dump())
                                     : a.value("description", std::string()));
      messages_.push_back({p.value("type", std::string()), text});
    } else if (method == "Runtime.exceptionThrown") {
      const nlohmann::json& d = p["exceptionDetails"];
      std::string text = d.value("text", std::string());
      if (d.contains("exception")) text += " " + d["exception"].value("description", std::string());
      messages_.push_back({"exception", text});
    } else if (method == "Log.entryAdded") {
      const nlohmann::json& e = p["entry"];
      messages_.push_back({e.value("level", std::string()),
                           e.value("text", std::string()) + " " + e.value("url", std::string())});
    }
  }

  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  int last_id_ = 0;
  std::string session_, buffer_;
  std::vector<Message> messages_;
};

}  // namespace armtwin::experiments::twin::webtest
