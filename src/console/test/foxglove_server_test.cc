// FoxgloveServer in process: subscriptions, client channels, time and status messages.
#include "console/foxglove_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "console/test/ws_client.h"
#include "core/error.h"

namespace mbl::console {
namespace {

using nlohmann::json;
using test::Client;
using test::Received;

ServerOptions TestOptions() {
  ServerOptions o;
  o.port = 0;
  o.web_dir = "";
  o.metadata_json = R"({"mode":"test"})";
  return o;
}

struct Server {
  FoxgloveServer server;
  uint32_t a = server.AddChannel({"/a", "test.A", "{}"});
  uint32_t b = server.AddChannel({"/b", "test.B", "{}", "json", false});
  std::mutex mutex;
  std::vector<ClientMessage> messages;
  std::vector<uint32_t> subscribed;

  explicit Server(ServerOptions options = TestOptions()) : server(std::move(options)) {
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
  // The server's threads call the callbacks above: stop them before the members they write go.
  ~Server() { server.Stop(); }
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
  ASSERT_TRUE(c.WaitForMessage(
      11, [](const json& j) { return j["n"] == 2; }, 5));

  // Unsubscribed: no more messages on /a; /b still works.
  c.SendText(json{{"op", "unsubscribe"}, {"subscriptionIds", {10}}}.dump());
  ASSERT_TRUE(Eventually([&] { return !s.server.HasSubscribers(s.a); }));
  s.server.Publish(s.a, 1, R"({"n":3})");
  s.server.Publish(s.b, 1, R"({"n":4})");
  ASSERT_TRUE(c.WaitForMessage(
      11, [](const json& j) { return j["n"] == 4; }, 5));
  EXPECT_FALSE(c.WaitForMessage(10, {}, 0.3).has_value());

  s.server.BroadcastTime(777);
  const auto time = c.WaitFor(
      [](const Received& r) { return r.opcode == MG_WEBSOCKET_OPCODE_BINARY && !r.data.empty() && r.data[0] == 0x02; },
      5);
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

// What a hostile web page could do while the console runs: open a WebSocket from its own
// origin (browsers let any page try) and drive the robot. Only the console's own page, the
// origins the operator allows, and non-browser clients (no Origin) get in.
TEST(FoxgloveServer, RefusesWebSocketsFromOtherOrigins) {
  ServerOptions options = TestOptions();
  options.allow_origins = {"https://app.foxglove.dev"};
  Server s(options);
  const std::string port = std::to_string(s.server.Port());
  EXPECT_FALSE(Client(s.server.Port(), test::WithOrigin("http://evil.example")).Connected());
  // A DNS-rebound name reaches 127.0.0.1 with its own origin: refused too.
  EXPECT_FALSE(Client(s.server.Port(), test::WithOrigin("http://evil.example:" + port)).Connected());
  EXPECT_FALSE(Client(s.server.Port(), test::WithOrigin("http://127.0.0.1:1")).Connected());
  EXPECT_FALSE(Client(s.server.Port(), test::WithOrigin("null")).Connected());
  for (const std::string& origin :
       std::vector<std::string>{"http://127.0.0.1:" + port, "http://localhost:" + port, "https://app.foxglove.dev"}) {
    Client c(s.server.Port(), test::WithOrigin(origin));
    EXPECT_TRUE(c.Connected()) << origin << ": " << c.Error();
    EXPECT_TRUE(c.WaitForOp("serverInfo", 5).has_value()) << origin;
  }
  Client tool(s.server.Port());  // Foxglove desktop, tests, scripts: no Origin
  EXPECT_TRUE(tool.Connected());
}

TEST(FoxgloveServer, RequiresTheFoxgloveSubprotocol) {
  Server s;
  EXPECT_FALSE(Client(s.server.Port(), test::WithSubprotocol("")).Connected());
  EXPECT_FALSE(Client(s.server.Port(), test::WithSubprotocol("chat")).Connected());
  EXPECT_TRUE(Client(s.server.Port(), test::WithSubprotocol("chat, foxglove.sdk.v1")).Connected());
  EXPECT_TRUE(Client(s.server.Port(), test::WithSubprotocol("foxglove.websocket.v1")).Connected());
}

TEST(FoxgloveServer, BeyondLoopbackATokenIsRequired) {
  ServerOptions options = TestOptions();
  options.bind = "0.0.0.0";
  Server s(options);
  const std::string url = s.server.Url();
  const size_t at = url.find("?token=");
  ASSERT_NE(at, std::string::npos) << url;
  const std::string token = url.substr(at + 7);
  EXPECT_GE(token.size(), 32u);
  EXPECT_FALSE(Client(s.server.Port()).Connected());
  EXPECT_FALSE(Client(s.server.Port(), test::WithPath("/?token=wrong")).Connected());
  EXPECT_FALSE(Client(s.server.Port(), test::WithPath("/?token=" + token.substr(1))).Connected());
  Client c(s.server.Port(), test::WithPath("/?token=" + token));
  EXPECT_TRUE(c.Connected()) << c.Error();
  EXPECT_TRUE(c.WaitForOp("serverInfo", 5).has_value());
  // On loopback there is none: the URL is the plain one.
  Server local;
  EXPECT_EQ(local.server.Url(), "http://127.0.0.1:" + std::to_string(local.server.Port()) + "/");
}

TEST(FoxgloveServer, ARefusedBindAddressIsNamed) {
  for (const char* bad : {"999.999.1.1", "1.2.3", "example.com", "127.0.0.1 ", ""}) {
    ServerOptions options = TestOptions();
    options.bind = bad;
    FoxgloveServer server(options);
    try {
      server.Start();
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--bind: expected an IPv4 address"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(IsLoopback("127.0.0.1") && IsLoopback("127.1.2.3") && IsLoopback("::1") && IsLoopback("localhost"));
  EXPECT_FALSE(IsLoopback("0.0.0.0") || IsLoopback("::") || IsLoopback("192.168.1.5"));
}

TEST(FoxgloveServer, AnOversizedMessageClosesTheConnection) {
  Server s;
  Client c(s.server.Port());
  ASSERT_TRUE(c.Connected());
  ASSERT_TRUE(c.WaitForOp("advertise", 5).has_value());
  c.SendText(std::string(kMaxClientMessageBytes + 1, ' '));
  ASSERT_TRUE(Eventually([&] { return s.server.ClientCount() == 0; }));
  // Others are still served.
  Client d(s.server.Port());
  EXPECT_TRUE(d.Connected());
}

}  // namespace
}  // namespace mbl::console
