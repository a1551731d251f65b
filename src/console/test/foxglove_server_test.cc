// FoxgloveServer in process: subscriptions, client channels, time and status messages.
#include "console/foxglove_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "console/test/ws_client.h"

namespace mbl::console {
namespace {

using nlohmann::json;
using test::Client;
using test::Received;

struct Server {
  FoxgloveServer server{[] {
    ServerOptions o;
    o.port = 0;
    o.web_dir = "";
    o.metadata_json = R"({"mode":"test"})";
    return o;
  }()};
  uint32_t a = server.AddChannel({"/a", "test.A", "{}"});
  uint32_t b = server.AddChannel({"/b", "test.B", "{}", "json", false});
  std::mutex mutex;
  std::vector<ClientMessage> messages;
  std::vector<uint32_t> subscribed;

  Server() {
    server.OnClientMessage([this](const ClientMessage& m) {
      std::lock_guard lock(mutex);
      messages.push_back(m);
    });
    server.OnSubscribe([this](uint64_t, uint32_t channel) {
      std::lock_guard lock(mutex);
      subscribed.push_back(channel);
    });
    server.Start();
  }
};

bool Eventually(const std::function<bool()>& f) {
  for (int i = 0; i < 200; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(FoxgloveServer, AdvertisesAndPublishesToSubscribersOnly) {
  Server s;
  ASSERT_GT(s.server.Port(), 0);
  Client c(s.server.Port());
  ASSERT_TRUE(c.Connected()) << c.Error();
  const auto info = c.WaitForOp("serverInfo");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ((*info)["metadata"]["mode"], "test");
  EXPECT_FALSE((*info)["sessionId"].get<std::string>().empty());
  const auto adv = c.WaitForOp("advertise");
  ASSERT_TRUE(adv.has_value());
  ASSERT_EQ((*adv)["channels"].size(), 2u);
  EXPECT_EQ((*adv)["channels"][1]["topic"], "/b");
  EXPECT_EQ((*adv)["channels"][1]["schemaName"], "test.B");

  c.Subscribe(10, s.a);
  c.Subscribe(11, s.b);
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard lock(s.mutex);
    return s.subscribed.size() == 2;
  }));
  EXPECT_TRUE(s.server.HasSubscribers(s.a));
  s.server.Publish(s.a, 1234567890123ull, R"({"n":1})");
  uint64_t t = 0;
  const auto m = c.WaitForMessage(10, {}, 5, &t);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ((*m)["n"], 1);
  EXPECT_EQ(t, 1234567890123ull);
  s.server.PublishTo(1, s.b, 5, R"({"n":2})");
  ASSERT_TRUE(c.WaitForMessage(11, [](const json& j) { return j["n"] == 2; }, 5));

  // Unsubscribed: no more messages on /a; /b still works.
  c.SendText(json{{"op", "unsubscribe"}, {"subscriptionIds", {10}}}.dump());
  ASSERT_TRUE(Eventually([&] { return !s.server.HasSubscribers(s.a); }));
  s.server.Publish(s.a, 1, R"({"n":3})");
  s.server.Publish(s.b, 1, R"({"n":4})");
  ASSERT_TRUE(c.WaitForMessage(11, [](const json& j) { return j["n"] == 4; }, 5));
  EXPECT_FALSE(c.WaitForMessage(10, {}, 0.3).has_value());

  s.server.BroadcastTime(777);
  const auto time = c.WaitFor(
      [](const Received& r) { return r.opcode == MG_WEBSOCKET_OPCODE_BINARY && !r.data.empty() && r.data[0] == 0x02; }, 5);
  ASSERT_TRUE(time.has_value());
  ASSERT_EQ(time->data.size(), 9u);
  uint64_t ns = 0;
  std::memcpy(&ns, time->data.data() + 1, 8);
  EXPECT_EQ(ns, 777u);
}

TEST(FoxgloveServer, ClientMessagesAndBadInput) {
  Server s;
  Client c(s.server.Port());
  ASSERT_TRUE(c.Connected());
  ASSERT_TRUE(c.WaitForOp("advertise").has_value());

  // Before its channel is advertised, a client message is an error.
  c.Command({{"cmd", "x"}});
  auto st = c.WaitForOp("status");
  ASSERT_TRUE(st.has_value());
  EXPECT_NE((*st)["message"].get<std::string>().find("not advertised"), std::string::npos);

  c.Advertise();
  c.Command({{"cmd", "hello"}});
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard lock(s.mutex);
    return !s.messages.empty();
  }));
  {
    std::lock_guard lock(s.mutex);
    EXPECT_EQ(s.messages[0].topic, "/command");
    EXPECT_EQ(s.messages[0].encoding, "json");
    EXPECT_EQ(json::parse(s.messages[0].payload)["cmd"], "hello");
  }

  for (const std::string& bad : {std::string("[1,2"), std::string(R"({"op":"nosuch"})"), std::string(R"({"no":"op"})"),
                                 std::string(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})"),
                                 std::string(R"({"op":"subscribe","subscriptions":7})"),
                                 std::string(R"({"op":"advertise","channels":[{"topic":"/x"}]})")}) {
    c.SendText(bad);
    const auto e = c.WaitForOp("status", 5);
    ASSERT_TRUE(e.has_value()) << bad;
    EXPECT_EQ((*e)["level"], 2) << bad;
  }
  c.SendBinary(std::string("\x07", 1));
  ASSERT_TRUE(c.WaitForOp("status", 5).has_value());
  c.SendBinary(std::string("\x01\x01", 2));
  ASSERT_TRUE(c.WaitForOp("status", 5).has_value());
  // Still serving.
  c.Subscribe(1, s.a);
  ASSERT_TRUE(Eventually([&] { return s.server.HasSubscribers(s.a); }));
  s.server.Publish(s.a, 1, R"({"ok":true})");
  ASSERT_TRUE(c.WaitForMessage(1, {}, 5).has_value());
  EXPECT_EQ(s.server.ClientCount(), 1u);
}

TEST(FoxgloveServer, StopsWithClientsConnected) {
  auto s = std::make_unique<Server>();
  Client c1(s->server.Port()), c2(s->server.Port());
  ASSERT_TRUE(c1.Connected() && c2.Connected());
  ASSERT_TRUE(Eventually([&] { return s->server.ClientCount() == 2; }));
  c1.Subscribe(1, s->a);
  ASSERT_TRUE(Eventually([&] { return s->server.HasSubscribers(s->a); }));
  for (int i = 0; i < 500; ++i) s->server.Publish(s->a, static_cast<uint64_t>(i), std::string(10000, ' ') + "{}");
  s->server.Stop();
  s->server.Stop();  // idempotent
  s.reset();
}

}  // namespace
}  // namespace mbl::console
