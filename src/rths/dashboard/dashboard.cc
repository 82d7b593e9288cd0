#include "rths/dashboard/dashboard.h"

#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "rths/core/error.h"
#include "rths/dashboard/page.h"
#include "rths/lablink/endpoint.h"

namespace rths::dashboard {
namespace {

std::string RandomToken() {
  std::random_device rd;  // /dev/urandom
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", static_cast<std::uint32_t>(rd()));
  return t;
}

// Compares without an early exit, so the time taken does not tell how much of a guess matched.
bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

void Reply(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(), "application/json");
}

void ReplyError(httplib::Response& res, int status, const std::string& message) {
  Reply(res, status, {{"ok", false}, {"error", message}});
}

}  // namespace

Endpoint ParseDashboardEndpoint(const std::string& text, bool allow_remote) {
  const auto colon = text.rfind(':');
  auto fail = [&](const std::string& why) {
    return ConfigError(fmt::format("--dashboard '{}': {}; expected HOST:PORT, e.g. 127.0.0.1:8080 (port 0: any free port)",
                                   text, why));
  };
  if (colon == std::string::npos || colon == 0) throw fail("no HOST:PORT");
  Endpoint e;
  e.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  const auto r = std::from_chars(port.data(), port.data() + port.size(), e.port);
  if (port.empty() || r.ec != std::errc() || r.ptr != port.data() + port.size() || e.port < 0 || e.port > 65535)
    throw fail(fmt::format("port '{}' is not an integer in 0..65535", port));
  sockaddr_in a{};
  try {
    a = lablink::ResolveEndpoint({e.host, e.port}, /*allow_remote=*/true, fmt::format("--dashboard '{}'", text));
  } catch (const std::runtime_error& ex) {
    throw ConfigError(ex.what());
  }
  if (!allow_remote && !lablink::IsLoopback(a))
    throw ConfigError(fmt::format("--dashboard '{}': '{}' is not a loopback address; the dashboard is served on this "
                                  "machine only (127.0.0.0/8, localhost) unless --allow-remote is given",
                                  text, e.host));
  return e;
}

struct Dashboard::Server {
  httplib::Server http;
};

Dashboard::Dashboard(DashboardOptions options) : options_(std::move(options)) {
  if (!(options_.sample_hz > 0)) throw ConfigError(fmt::format("dashboard sample_hz = {}: must be > 0", options_.sample_hz));
  if (!(options_.history_s > 0)) throw ConfigError(fmt::format("dashboard history_s = {}: must be > 0", options_.history_s));
  const Endpoint ep = ParseDashboardEndpoint(options_.endpoint, options_.allow_remote);
  token_ = options_.token.empty() ? RandomToken() : options_.token;
  server_ = std::make_unique<Server>();
  auto& http = server_->http;

  auto token_ok = [this](const httplib::Request& req) {
    std::string t = req.get_header_value("X-RTHS-Token");
    if (t.empty() && req.has_param("token")) t = req.get_param_value("token");
    const bool ok = SameToken(t, token_);
    if (!ok) refused_.fetch_add(1, std::memory_order_relaxed);
    return ok;
  };

  http.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(kPage, "text/html; charset=utf-8");
  });

  http.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mutex_);
    nlohmann::json ch = nlohmann::json::array();
    for (std::size_t c = 0; c < names_.size(); ++c)
      ch.push_back({{"name", names_[c]}, {"unit", units_[c]}, {"description", descriptions_[c]}});
    Reply(res, 200,
          {{"run", run_info_},
           {"run_id", run_id_},
           {"active", run_ != nullptr},
           {"channels", ch},
           {"default_channels", defaults_},
           {"parameters", run_ && run_->parameters ? run_->parameters->ToJson() : nlohmann::json::array()},
           {"controls", {"stop", "parameter"}},
           {"token_header", "X-RTHS-Token"}});
  });

  // The status and telemetry answers (mutex_ held by the caller).
  auto status_json = [this] {
    nlohmann::json st;
    if (run_ && run_->status) st = run_->status();
    else if (!final_status_.is_null()) st = final_status_;
    else st = {{"phase", "waiting"}};
    double t = 0;
    if (kept_ > 0 && t_channel_ >= 0) t = history_[((kept_ - 1) % capacity_) * channels_ + static_cast<std::size_t>(t_channel_)];
    else if (run_info_.is_object()) t = static_cast<double>(last_sample_) / run_info_.value("rate_hz", 1.0);
    return nlohmann::json{{"run_id", run_id_},
                          {"status", st},
                          {"rows_received", rows_received()},
                          {"samples", kept_ ? last_sample_ + 1 : 0},
                          {"time_s", t},
                          {"refused", refused()}};
  };
  http.Get("/api/status", [this, status_json](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mutex_);
    Reply(res, 200, status_json());
  });
  // The kept rows since `since` of the named channels; "" or the error (400).
  auto telemetry_json = [this](const httplib::Request& req, nlohmann::json& out) -> std::string {
    std::uint64_t since = 0;
    if (req.has_param("since")) {
      const std::string s = req.get_param_value("since");
      const auto r = std::from_chars(s.data(), s.data() + s.size(), since);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        return fmt::format("since = '{}': not a non-negative integer", s);
    }
    std::vector<int> cols;
    std::vector<std::string> names;
    if (req.has_param("channels") && !req.get_param_value("channels").empty()) {
      std::stringstream ss(req.get_param_value("channels"));
      std::string name;
      while (std::getline(ss, name, ',')) {
        auto it = std::find(names_.begin(), names_.end(), name);
        if (it == names_.end())
          return fmt::format("channels: unknown channel '{}' in this run", name);
        cols.push_back(static_cast<int>(it - names_.begin()));
        names.push_back(name);
      }
    }
    const std::uint64_t oldest = kept_ > capacity_ ? kept_ - capacity_ : 0;
    std::uint64_t from = std::max(since, oldest);
    if (from > kept_) from = kept_;
    const std::uint64_t to = std::min<std::uint64_t>(kept_, from + 4096);
    nlohmann::json sample = nlohmann::json::array(), t = nlohmann::json::array(), data = nlohmann::json::object();
    std::vector<nlohmann::json> col(cols.size(), nlohmann::json::array());
    for (std::uint64_t i = from; i < to; ++i) {
      const std::size_t slot = static_cast<std::size_t>(i % capacity_);
      const double* row = &history_[slot * channels_];
      sample.push_back(sample_[slot]);
      t.push_back(t_channel_ >= 0 ? row[t_channel_] : static_cast<double>(sample_[slot]) / run_info_.value("rate_hz", 1.0));
      for (std::size_t c = 0; c < cols.size(); ++c) col[c].push_back(row[cols[c]]);
    }
    for (std::size_t c = 0; c < cols.size(); ++c) data[names[c]] = std::move(col[c]);
    out = {{"run_id", run_id_}, {"next", to}, {"sample", sample}, {"t", t}, {"data", data}};
    return "";
  };
  http.Get("/api/telemetry", [this, telemetry_json](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard lock(mutex_);
    nlohmann::json j;
    if (std::string err = telemetry_json(req, j); !err.empty()) return ReplyError(res, 400, err);
    Reply(res, 200, j);
  });
  // Both in one answer (what the page polls): {"status": /api/status, "telemetry": /api/telemetry}.
  http.Get("/api/poll", [this, status_json, telemetry_json](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard lock(mutex_);
    nlohmann::json j;
    if (std::string err = telemetry_json(req, j); !err.empty()) return ReplyError(res, 400, err);
    Reply(res, 200, {{"status", status_json()}, {"telemetry", j}});
  });

  http.Get("/api/parameters", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mutex_);
    Reply(res, 200, run_ && run_->parameters ? run_->parameters->ToJson() : nlohmann::json::array());
  });

  http.Post("/api/stop", [this, token_ok](const httplib::Request& req, httplib::Response& res) {
    if (!token_ok(req)) return ReplyError(res, 403, "wrong or missing token: nothing was changed");
    std::lock_guard lock(mutex_);
    if (!run_ || !run_->stop) return ReplyError(res, 409, "no test is running");
    run_->stop();
    Reply(res, 200, {{"ok", true}, {"action", "stop"}, {"reason", "operator"}});
  });

  http.Post("/api/parameter", [this, token_ok](const httplib::Request& req, httplib::Response& res) {
    if (!token_ok(req)) return ReplyError(res, 403, "wrong or missing token: nothing was changed");
    if (!req.has_param("name")) return ReplyError(res, 400, "parameter: the field 'name' is missing");
    if (!req.has_param("value")) return ReplyError(res, 400, "parameter: the field 'value' is missing");
    const std::string name = req.get_param_value("name"), text = req.get_param_value("value");
    double v = 0;
    if (text == "null" || text == "auto") {
      v = std::nan("");
    } else {
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
        return ReplyError(res, 400, fmt::format("parameter {}: value '{}' is not a number", name, text));
    }
    std::lock_guard lock(mutex_);
    if (!run_ || !run_->parameters) return ReplyError(res, 409, "no test is running");
    if (std::string err = run_->parameters->Set(name, v); !err.empty()) return ReplyError(res, 400, err);
    const double now = run_->parameters->Get(name);
    Reply(res, 200, {{"ok", true}, {"name", name}, {"value", std::isnan(now) ? nlohmann::json() : nlohmann::json(now)}});
  });

  if (ep.port == 0) {
    port_ = http.bind_to_any_port(ep.host);
    if (port_ <= 0) throw std::runtime_error(fmt::format("--dashboard {}: cannot bind a port on {}", options_.endpoint, ep.host));
  } else {
    if (!http.bind_to_port(ep.host, ep.port))
      throw std::runtime_error(fmt::format("--dashboard {}: cannot bind {}:{} (in use?)", options_.endpoint, ep.host, ep.port));
    port_ = ep.port;
  }
  url_ = fmt::format("http://{}:{}/", ep.host, port_);
  thread_ = std::thread([this] { server_->http.listen_after_bind(); });
  // Serving before the constructor returns: httplib's stop() does nothing to a server that has
  // not entered its accept loop yet, so a Stop() right after construction would otherwise hang.
  for (int i = 0; i < 5000 && !server_->http.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Dashboard::~Dashboard() { Stop(); }

void Dashboard::Stop() {
  if (!thread_.joinable()) return;
  server_->http.stop();
  thread_.join();
}

void Dashboard::BeginRun(const runtime::LiveRun& run) {
  if (!run.layout || run.layout->channel_count() == 0) throw std::invalid_argument("Dashboard::BeginRun: no channels");
  const Recording& l = *run.layout;
  std::vector<std::string> names;
  for (std::size_t c = 0; c < l.channel_count(); ++c) names.push_back(l.name(static_cast<int>(c)));
  std::vector<std::string> defaults;
  for (const auto& want : options_.channels) {
    if (std::find(names.begin(), names.end(), want) == names.end()) {
      std::string have;
      for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
      throw ConfigError(fmt::format("--dashboard-channels: unknown channel '{}' (this run records: {})", want, have));
    }
    defaults.push_back(want);
  }
  if (defaults.empty()) {
    // A default per layout: the interface of a hybrid test, the blend of a rotor RTDS test, the
    // forces and currents of a rail HIL test.
    for (const char* c : {"xd", "xm", "fm", "i_cmd", "z", "x", "F_meas", "gamma", "f_desired", "f_measured", "i_coil"})
      if (std::find(names.begin(), names.end(), c) != names.end()) defaults.emplace_back(c);
    for (std::size_t c = 0; c < names.size() && defaults.size() < 4; ++c)
      if (names[c] != "t" && std::find(defaults.begin(), defaults.end(), names[c]) == defaults.end())
        defaults.push_back(names[c]);
  }
  std::lock_guard lock(mutex_);
  run_ = &run;
  ++run_id_;
  run_info_ = {{"scenario", run.scenario}, {"mode", run.mode}, {"rate_hz", run.rate_hz}};
  final_status_ = nullptr;
  names_ = std::move(names);
  units_.clear();
  descriptions_.clear();
  for (std::size_t c = 0; c < l.channel_count(); ++c) {
    units_.push_back(l.unit(static_cast<int>(c)));
    descriptions_.push_back(l.description(static_cast<int>(c)));
  }
  defaults_ = std::move(defaults);
  channels_ = names_.size();
  decimation_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(run.rate_hz / options_.sample_hz)));
  capacity_ = std::max<std::size_t>(
      16, static_cast<std::size_t>(std::ceil(options_.history_s * run.rate_hz / static_cast<double>(decimation_))));
  history_.assign(capacity_ * channels_, 0.0);
  sample_.assign(capacity_, 0);
  kept_ = 0;
  last_sample_ = 0;
  auto it = std::find(names_.begin(), names_.end(), "t");
  t_channel_ = it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void Dashboard::EndRun(const nlohmann::json& final_status) {
  std::lock_guard lock(mutex_);
  final_status_ = final_status;
  run_ = nullptr;
}

void Dashboard::OnRows(std::uint64_t first_sample, std::span<const double> rows, std::size_t n) {
  rows_received_.fetch_add(n, std::memory_order_relaxed);
  std::lock_guard lock(mutex_);
  if (channels_ == 0 || rows.size() < n * channels_) return;
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint64_t s = first_sample + r;
    if (s % decimation_ != 0) continue;
    const std::size_t slot = static_cast<std::size_t>(kept_ % capacity_);
    std::copy_n(rows.data() + r * channels_, channels_, history_.data() + slot * channels_);
    sample_[slot] = s;
    ++kept_;
  }
  if (n) last_sample_ = first_sample + n - 1;
}

}  // namespace rths::dashboard
