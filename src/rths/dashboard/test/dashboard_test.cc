// The dashboard's API and its feed: rows from the recorder side arrive decimated and unchanged,
// control without the right token is refused (403) and changes nothing, parameters keep their
// range; the TelemetryTap hands on every row exactly once, in order.
#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rths/core/error.h"
#include "rths/dashboard/dashboard.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/telemetry.h"

namespace rths::dashboard {
namespace {

TEST(ParameterRegistry, SetKeepsTheRangeAndNamesTheProblem) {
  runtime::ParameterRegistry r;
  const std::atomic<double>* s = r.Add("current_scale", "1", "multiplier", 1.0, 0.0, 2.0);
  const std::atomic<double>* g = r.Add("gamma", "1", "blend", std::nan(""), 0.0, 1.0, true);
  EXPECT_EQ(r.Set("current_scale", 0.5), "");
  EXPECT_EQ(s->load(), 0.5);
  const std::string e = r.Set("current_scale", 2.5);
  EXPECT_NE(e.find("current_scale"), std::string::npos) << e;
  EXPECT_NE(e.find("2.5"), std::string::npos) << e;
  EXPECT_EQ(s->load(), 0.5);  // unchanged
  EXPECT_NE(r.Set("current_scale", std::nan("")), "");
  EXPECT_EQ(s->load(), 0.5);
  EXPECT_NE(r.Set("kp", 1.0).find("unknown parameter \"kp\""), std::string::npos);
  EXPECT_TRUE(std::isnan(g->load()));
  EXPECT_EQ(r.Set("gamma", 0.25), "");
  EXPECT_EQ(g->load(), 0.25);
  EXPECT_EQ(r.Set("gamma", std::nan("")), "");  // back to the schedule
  EXPECT_TRUE(std::isnan(g->load()));
  EXPECT_THROW(r.Add("gamma", "", "", 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(r.Add("k", "", "", 3.0, 0.0, 1.0), std::invalid_argument);
  // Accepted sets are counted, refused ones not: current_scale 0.5 (refused 2.5 and NaN), gamma
  // 0.25 then NaN.
  const nlohmann::json j = r.ToJson();
  EXPECT_EQ(j[0]["sets"], 1);
  EXPECT_EQ(j[1]["sets"], 2);
  EXPECT_EQ(r.Find("current_scale")->sets.load(), 1u);
}

struct Summing final : runtime::RowConsumer {
  std::uint64_t rows = 0, next = 0;
  bool in_order = true;
  double sum = 0;
  void OnRows(std::uint64_t first, std::span<const double> r, std::size_t n) override {
    in_order = in_order && first == next;
    next = first + n;
    rows += n;
    for (std::size_t i = 0; i < n; ++i) sum += r[2 * i] + r[2 * i + 1];
  }
};

TEST(TelemetryTap, HandsOnEveryRowOnceInOrder) {
  Summing sink;
  runtime::TelemetryTap tap(2, &sink, 1 << 14, 0.001);
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const double row[2] = {static_cast<double>(k), 1.0};
    ASSERT_TRUE(tap.Push(row));
  }
  tap.Close();
  EXPECT_EQ(tap.overflows(), 0u);
  EXPECT_EQ(sink.rows, static_cast<std::uint64_t>(n));
  EXPECT_TRUE(sink.in_order);
  EXPECT_DOUBLE_EQ(sink.sum, n * (n - 1) / 2.0 + n);  // Σk + Σ1
}

TEST(Dashboard, RefusesNonLoopbackWithoutAllowRemote) {
  DashboardOptions o;
  o.endpoint = "8.8.8.8:0";
  EXPECT_THROW({ Dashboard d(o); }, ConfigError);
  o.endpoint = "127.0.0.1:99999";
  EXPECT_THROW({ Dashboard d(o); }, ConfigError);
}

class DashboardApi : public ::testing::Test {
 protected:
  void SetUp() override {
    rec_.Add("t", "s", "time");
    rec_.Add("x", "m", "displacement");
    rec_.Reserve(1);
    scale_ = params_.Add("current_scale", "1", "multiplier", 1.0, 0.0, 2.0);
    run_.scenario = "unit";
    run_.mode = "virtual";
    run_.rate_hz = 1000;
    run_.layout = &rec_;
    run_.parameters = &params_;
    run_.stop = [this] { ++stops_; };
    run_.status = [] { return nlohmann::json{{"phase", "running"}}; };
    DashboardOptions o;
    o.sample_hz = 100;  // every 10th row of 1000 Hz
    o.token = "secret-token";
    dash_ = std::make_unique<Dashboard>(o);
    dash_->BeginRun(run_);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", dash_->port());
  }
  Recording rec_;
  runtime::ParameterRegistry params_;
  const std::atomic<double>* scale_ = nullptr;
  runtime::LiveRun run_;
  int stops_ = 0;
  std::unique_ptr<Dashboard> dash_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(DashboardApi, TelemetryIsTheDecimatedRowsUnchanged) {
  std::vector<double> rows;
  for (int k = 0; k < 1000; ++k) {
    rows.push_back(k / 1000.0);
    rows.push_back(std::sin(0.01 * k));
  }
  dash_->rows()->OnRows(0, rows, 1000);
  auto r = client_->Get("/api/telemetry?since=0&channels=x");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  auto j = nlohmann::json::parse(r->body);
  ASSERT_EQ(j["next"], 100);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(j["sample"][i], 10 * i);
    EXPECT_EQ(j["t"][i].get<double>(), (10 * i) / 1000.0);
    EXPECT_EQ(j["data"]["x"][i].get<double>(), std::sin(0.01 * (10 * i)));  // bit for bit
  }
  // Only what is new since the last answer.
  j = nlohmann::json::parse(client_->Get("/api/telemetry?since=100&channels=x")->body);
  EXPECT_EQ(j["next"], 100);
  EXPECT_TRUE(j["t"].empty());
  EXPECT_EQ(client_->Get("/api/telemetry?channels=nope")->status, 400);
  auto st = nlohmann::json::parse(client_->Get("/api/status")->body);
  EXPECT_EQ(st["samples"], 1000);
  EXPECT_DOUBLE_EQ(st["time_s"].get<double>(), 0.99);
  EXPECT_EQ(st["status"]["phase"], "running");
}

TEST_F(DashboardApi, ControlNeedsTheToken) {
  EXPECT_EQ(client_->Post("/api/stop", "", "application/x-www-form-urlencoded")->status, 403);
  httplib::Headers wrong{{"X-RTHS-Token", "secret-tokeN"}};
  EXPECT_EQ(client_->Post("/api/stop", wrong, "", "application/x-www-form-urlencoded")->status, 403);
  EXPECT_EQ(client_->Post("/api/parameter", wrong, "name=current_scale&value=0", "application/x-www-form-urlencoded")->status,
            403);
  EXPECT_EQ(stops_, 0);
  EXPECT_EQ(scale_->load(), 1.0);
  EXPECT_EQ(dash_->refused(), 3u);

  httplib::Headers right{{"X-RTHS-Token", "secret-token"}};
  auto r = client_->Post("/api/parameter", right, "name=current_scale&value=3", "application/x-www-form-urlencoded");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("current_scale"), std::string::npos) << r->body;
  EXPECT_EQ(scale_->load(), 1.0);
  EXPECT_EQ(client_->Post("/api/parameter", right, "name=current_scale&value=abc", "application/x-www-form-urlencoded")->status,
            400);
  EXPECT_EQ(client_->Post("/api/parameter", right, "name=current_scale&value=0.25", "application/x-www-form-urlencoded")->status,
            200);
  EXPECT_EQ(scale_->load(), 0.25);
  // The token as a form field works as well as the header.
  EXPECT_EQ(client_->Post("/api/stop", "token=secret-token", "application/x-www-form-urlencoded")->status, 200);
  EXPECT_EQ(stops_, 1);
  auto p = nlohmann::json::parse(client_->Get("/api/parameters")->body);
  EXPECT_EQ(p[0]["name"], "current_scale");
  EXPECT_EQ(p[0]["value"], 0.25);

  dash_->EndRun({{"phase", "stopped"}, {"reason", "operator"}});
  EXPECT_EQ(client_->Post("/api/stop", right, "", "application/x-www-form-urlencoded")->status, 409);
  auto st = nlohmann::json::parse(client_->Get("/api/status")->body);
  EXPECT_EQ(st["status"]["reason"], "operator");
}

}  // namespace
}  // namespace rths::dashboard
