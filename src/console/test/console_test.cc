// `mbl console` end to end: the binary runs (live or replay) on a free loopback port and a
// civetweb WebSocket client speaks the Foxglove protocol v1 to it (docs/console.md).
#include <arpa/inet.h>
#include <civetweb.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "app/test/run_mbl.h"
#include "console/test/ws_client.h"
#include "record/mcap.h"
#include "record/recorder.h"
#include "record/ros2_image.h"

namespace {

using mbl::test::Client;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string Temp(const std::string& name) { return mbl::test::TempPath(name); }
/// The name a command gives for a Temp() file: the console writes into --out-dir (TempDir()).
std::string InOutDir(const std::string& temp) { return std::filesystem::path(temp).filename().string(); }
const std::string kScene = std::string(MBL_THIRD_PARTY_DIR) + "/eyesim/rect4.maz";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// `mbl console ARGS --port 0` as a child process; the port is read from the URL it prints.
class Console {
 public:
  explicit Console(const std::string& args) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      const std::string out_dir =
          args.find("--out-dir") == std::string::npos ? " --out-dir " + ::testing::TempDir() : "";
      const std::string command =
          "exec " + mbl::test::MblPath() + " console " + args + out_dir + " --port 0 --exit-after 120";
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
    char line[512];
    while (out_ && fgets(line, sizeof line, out_)) {
      const std::string text = line;
      const size_t at = text.find("http://127.0.0.1:");
      if (at == std::string::npos) continue;
      port_ = std::stoi(text.substr(at + 17));
      url_ = text.substr(at, text.find_last_not_of("\r\n") + 1 - at);
      break;
    }
  }
  ~Console() { Stop(); }
  int Port() const { return port_; }
  const std::string& Url() const { return url_; }  ///< as printed
  /// SIGTERM; returns the exit code (-1 when it did not exit by itself).
  int Stop() {
    if (pid_ <= 0) return code_;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = 0;
    if (out_) fclose(out_);
    out_ = nullptr;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return code_;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0;
  std::string url_;
  int code_ = -1;
};

/// serverInfo, then advertise: the channel id of each topic.
std::map<std::string, uint32_t> Handshake(Client& c, const std::string& mode) {
  std::map<std::string, uint32_t> ids;
  const auto info = c.WaitForOp("serverInfo");
  EXPECT_TRUE(info.has_value());
  if (!info) return ids;
  EXPECT_EQ((*info)["name"], "mbl");
  EXPECT_EQ((*info)["metadata"]["mode"], mode);
  const auto caps = (*info)["capabilities"];
  EXPECT_NE(std::find(caps.begin(), caps.end(), "clientPublish"), caps.end());
  const auto adv = c.WaitForOp("advertise");
  EXPECT_TRUE(adv.has_value());
  if (!adv) return ids;
  for (const auto& ch : (*adv)["channels"]) {
    ids[ch["topic"]] = ch["id"].get<uint32_t>();
    EXPECT_EQ(ch["encoding"], "json");
    EXPECT_EQ(ch["schemaEncoding"], "jsonschema");
  }
  for (const char* topic : {"/frame", "/map", "/camera", "/edges", "/console"}) EXPECT_TRUE(ids.count(topic)) << topic;
  return ids;
}

bool EchoContains(const json& state, const std::string& text) {
  for (const auto& line : state["echo"]) {
    if (line.get<std::string>().find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(Console, ServesTheFoxgloveProtocolAndTakesCommands) {
  Console server(kScene + " --speed 5 --seed 2");
  ASSERT_GT(server.Port(), 0) << "mbl console printed no URL";
  Client c(server.Port());
  ASSERT_TRUE(c.Connected()) << c.Error();
  auto ids = Handshake(c, "live");
  ASSERT_TRUE(ids.count("/frame"));

  c.Subscribe(1, ids["/frame"]);
  uint64_t t0 = 0;
  const auto frame = c.WaitForMessage(1, {}, 20, &t0);
  ASSERT_TRUE(frame.has_value());
  EXPECT_TRUE(frame->contains("decision"));
  EXPECT_TRUE(frame->contains("wall_time_ms"));
  EXPECT_NEAR(static_cast<double>(t0) / 1e9, (*frame)["t"].get<double>(), 1e-6);

  c.Subscribe(2, ids["/console"]);
  const auto state = c.WaitForMessage(2);
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ((*state)["mode"], "live");
  EXPECT_FALSE((*state)["rules"].empty());
  EXPECT_FALSE((*state)["monitors"].empty());

  // Manual mode, then drive forward: the odometry moves and the state says manual.
  c.Advertise();
  c.Command({{"cmd", "manual"}, {"on", true}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& s) { return s["manual"] == true; }));
  const auto before = c.WaitForMessage(1);
  ASSERT_TRUE(before.has_value());
  c.Command({{"cmd", "drive"}, {"v", 0.2}, {"omega", 0.0}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& s) { return EchoContains(s, "drive v=0.20"); }));
  const double x0 = (*before)["odometry"][0].get<double>(), y0 = (*before)["odometry"][1].get<double>();
  const auto moved = c.WaitForMessage(1, [&](const json& f) {
    return std::hypot(f["odometry"][0].get<double>() - x0, f["odometry"][1].get<double>() - y0) > 0.05;
  });
  ASSERT_TRUE(moved.has_value()) << "the robot did not move under manual drive";
  EXPECT_NEAR((*moved)["command"]["v"].get<double>(), 0.2, 1e-9);

  // Malformed input gets a status error; the server keeps working.
  c.SendText("{not json");
  const auto s1 = c.WaitForOp("status");
  ASSERT_TRUE(s1.has_value());
  EXPECT_EQ((*s1)["level"], 2);
  c.SendBinary(std::string("\x01\x01\x00", 3));  // shorter than its header
  const auto s2 = c.WaitForOp("status");
  ASSERT_TRUE(s2.has_value());
  EXPECT_NE((*s2)["message"].get<std::string>().find("header"), std::string::npos);
  c.Command({{"cmd", "drive"}, {"v", "fast"}});
  const auto s3 = c.WaitForOp("status");
  ASSERT_TRUE(s3.has_value());
  EXPECT_NE((*s3)["message"].get<std::string>().find("number"), std::string::npos) << (*s3)["message"];
  std::string junk("\x01\x01\x00\x00\x00", 5);
  junk += "[1,2";
  c.SendBinary(junk);
  ASSERT_TRUE(c.WaitForOp("status").has_value());
  c.Command({{"cmd", "manual"}, {"on", false}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& s) { return s["manual"] == false; }));
  ASSERT_TRUE(c.WaitForMessage(1).has_value()) << "no frames after the malformed messages";
  EXPECT_EQ(server.Stop(), 0);
}

/// GET `path`: the body ("" when the request failed) and the status code.
std::pair<int, std::string> HttpGet(int port, const std::string& path) {
  char error[256] = "";
  mg_init_library(0);
  const std::string request = "GET " + path + " HTTP/1.0\r\n\r\n";
  mg_connection* conn = mg_download("127.0.0.1", port, 0, error, sizeof error, "%s", request.c_str());
  if (!conn) return {0, error};
  const int status = mg_get_response_info(conn) ? mg_get_response_info(conn)->status_code : 0;
  std::string body;
  char buf[4096];
  for (int n; (n = mg_read(conn, buf, sizeof buf)) > 0;) body.append(buf, static_cast<size_t>(n));
  mg_close_connection(conn);
  return {status, body};
}

/// A WebSocket client on a raw socket that subscribes and then never reads (a stuck page).
class StuckClient {
 public:
  StuckClient(int port, const std::vector<uint32_t>& channels) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    int small = 4096;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    const std::string request =
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    if (send(fd_, request.data(), request.size(), 0) != static_cast<ssize_t>(request.size())) return;
    std::string response;
    char c = 0;
    while (response.find("\r\n\r\n") == std::string::npos && recv(fd_, &c, 1, 0) == 1) response += c;
    upgraded_ = response.find(" 101 ") != std::string::npos;
    json subs = json::array();
    for (size_t i = 0; i < channels.size(); ++i) subs.push_back({{"id", i + 1}, {"channelId", channels[i]}});
    SendText(json{{"op", "subscribe"}, {"subscriptions", subs}}.dump());
  }
  ~StuckClient() { Close(); }
  bool Upgraded() const { return upgraded_; }
  void Close() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

 private:
  void SendText(const std::string& text) {
    std::string frame;
    frame += '\x81';  // FIN, text
    if (text.size() < 126) {
      frame += static_cast<char>(0x80 | text.size());
    } else {
      frame += static_cast<char>(0x80 | 126);
      frame += static_cast<char>((text.size() >> 8) & 0xff);
      frame += static_cast<char>(text.size() & 0xff);
    }
    frame += std::string(4, '\0');  // mask key 0: the payload as is
    frame += text;
    send(fd_, frame.data(), frame.size(), 0);
  }
  int fd_ = -1;
  bool upgraded_ = false;
};

TEST(Console, AStuckClientDelaysNeitherTheSimulationNorOtherClients) {
  Console server(kScene + " --speed 5 --seed 2");
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  StuckClient stuck(server.Port(), {ids["/camera"], ids["/edges"], ids["/frame"], ids["/map"]});
  ASSERT_TRUE(stuck.Upgraded());
  c.Subscribe(1, ids["/frame"]);
  const auto first = c.WaitForMessage(1);
  ASSERT_TRUE(first.has_value());
  // 3 s of wall time: about 30 displayed frames and 15 s simulated at --speed 5.
  const auto end = Clock::now() + std::chrono::seconds(3);
  int frames = 0;
  json last = *first;
  while (Clock::now() < end) {
    if (auto f = c.WaitForMessage(1, {}, 0.5)) {
      ++frames;
      last = *f;
    }
  }
  EXPECT_GE(frames, 15);
  EXPECT_GE(last["t"].get<double>() - (*first)["t"].get<double>(), 9.0);
  stuck.Close();
  EXPECT_EQ(server.Stop(), 0);
}

TEST(Console, ServesTheBuildPageWithoutAWebDir) {
  Console server(kScene + " --web-dir /nonexistent");
  ASSERT_GT(server.Port(), 0);
  const auto [status, body] = HttpGet(server.Port(), "/");
  EXPECT_EQ(status, 200);
  EXPECT_NE(body.find("npm run build"), std::string::npos) << body;
}

TEST(Console, ServesTheWebDirectory) {
  const std::string dir = Temp("console-web");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/index.html") << "<!doctype html><title>console page</title>";
  std::ofstream(dir + "/app.js") << "console.log('mbl');";
  Console server(kScene + " --web-dir " + dir);
  ASSERT_GT(server.Port(), 0);
  auto [status, body] = HttpGet(server.Port(), "/");
  EXPECT_EQ(status, 200);
  EXPECT_NE(body.find("console page"), std::string::npos) << body;
  std::tie(status, body) = HttpGet(server.Port(), "/app.js");
  EXPECT_EQ(status, 200);
  EXPECT_EQ(body, "console.log('mbl');");
  EXPECT_EQ(HttpGet(server.Port(), "/nosuch.js").first, 404);
}

TEST(Console, RuleAddAndSaveWriteTheTable) {
  const std::string rules = Temp("console-rules.mbt");
  {
    std::ofstream out(rules);
    out << ReadAll(std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt");
  }
  Console server(kScene + " --speed 5 --rules " + rules);
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected()) << c.Error();
  auto ids = Handshake(c, "live");
  c.Subscribe(7, ids["/console"]);
  const auto state = c.WaitForMessage(7);
  ASSERT_TRUE(state.has_value());
  const size_t count = (*state)["rules"].size();
  c.Advertise();

  // A bad rule: the table's parse error, in words.
  c.Command({{"cmd", "rule_add"}, {"text", "~NOSUCH 5 10; nope"}});
  const auto bad = c.WaitForMessage(7, [](const json& s) { return EchoContains(s, "error: rule_add"); });
  ASSERT_TRUE(bad.has_value());
  EXPECT_TRUE(EchoContains(*bad, "NOSUCH"));

  c.Command({{"cmd", "rule_add"},
             {"text", "~RL90 7 =PSD_FRONT:5@100,0@300; console test rule"},
             {"support", {{{"name", "PURSUING"}, {"value", false}}}}});
  const auto added = c.WaitForMessage(7, [&](const json& s) { return s["rules"].size() == count + 1; });
  ASSERT_TRUE(added.has_value());
  EXPECT_TRUE((*added)["unsaved"].get<bool>());
  EXPECT_EQ((*added)["rules"].back()["action"], "RL90");
  c.Command({{"cmd", "rule_set"}, {"index", count}, {"level", 8}, {"weight", "3"}});
  ASSERT_TRUE(c.WaitForMessage(7, [&](const json& s) { return s["rules"].back()["level"] == 8; }));
  c.Command({{"cmd", "save"}});
  const auto saved = c.WaitForMessage(7, [](const json& s) { return s["unsaved"] == false; });
  ASSERT_TRUE(saved.has_value());
  const std::string text = ReadAll(rules);
  EXPECT_NE(text.find("RL90 8 3 !PURSUING ; console test rule"), std::string::npos) << text.substr(text.size() - 300);
  EXPECT_EQ(server.Stop(), 0);
}

TEST(Console, SaveRefusesToOverwriteTheBuiltInTable) {
  Console server(kScene + " --speed 5");
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  c.Subscribe(3, ids["/console"]);
  ASSERT_TRUE(c.WaitForMessage(3));
  c.Advertise();
  c.Command({{"cmd", "save"}});
  const auto s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("built-in"), std::string::npos);
  const std::string file = Temp("console-saved.mbt");
  c.Command({{"cmd", "save"}, {"file", InOutDir(file)}});
  ASSERT_TRUE(c.WaitForMessage(3, [&](const json& st) {
    return std::filesystem::path(st["rules_file"].get<std::string>()).filename() == InOutDir(file);
  }));
  EXPECT_EQ(ReadAll(file), ReadAll(std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt"));
}

// A command names only a file inside --out-dir: any web page that got a WebSocket open could
// otherwise write wherever the console's user can.
TEST(Console, FilesCommandsWriteStayInTheOutputDirectory) {
  const std::filesystem::path out = std::filesystem::path(Temp("console-out"));
  std::filesystem::create_directories(out);
  const std::filesystem::path outside = std::filesystem::path(Temp("console-outside"));
  std::filesystem::create_directories(outside);
  std::filesystem::create_symlink(outside, out / "link");
  Console server(kScene + " --speed 5 --out-dir " + out.string());
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  c.Subscribe(3, ids["/console"]);
  ASSERT_TRUE(c.WaitForMessage(3));
  c.Advertise();
  const std::string absolute = (outside / "abs.mcap").string();
  const std::vector<std::pair<json, std::string>> refused = {
      {{{"cmd", "record"}, {"on", true}, {"file", absolute}}, "not an absolute path"},
      {{{"cmd", "write_path"}, {"file", "../escape.svg"}}, "'..' is not allowed"},
      {{{"cmd", "save"}, {"file", "a/../../escape.mbt"}}, "'..' is not allowed"},
      {{{"cmd", "write_path"}, {"file", "link/escape.svg"}}, "leads out of the output directory"},
      {{{"cmd", "qtable_save"}, {"file", "/tmp/q.q"}}, "not an absolute path"},
  };
  for (const auto& [command, why] : refused) {
    c.Command(command);
    const auto status = c.WaitForOp("status");
    ASSERT_TRUE(status.has_value()) << command.dump();
    EXPECT_NE((*status)["message"].get<std::string>().find(why), std::string::npos) << (*status)["message"];
  }
  EXPECT_TRUE(std::filesystem::is_empty(outside));
  c.Command({{"cmd", "write_path"}, {"file", "inside.svg"}});
  ASSERT_TRUE(c.WaitForMessage(3, [](const json& st) { return EchoContains(st, "wrote the path"); }));
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "inside.svg"));
  EXPECT_EQ(server.Stop(), 0);
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(outside);
}

TEST(Console, BeyondLoopbackTheUrlCarriesAToken) {
  Console server(kScene + " --bind 0.0.0.0 --speed 5");
  ASSERT_GT(server.Port(), 0);
  const size_t at = server.Url().find("/?token=");
  ASSERT_NE(at, std::string::npos) << server.Url();
  EXPECT_FALSE(Client(server.Port()).Connected());  // no token
  Client c(server.Port(), mbl::test::WithPath(server.Url().substr(at)));
  ASSERT_TRUE(c.Connected()) << server.Url();
  Handshake(c, "live");
}

TEST(Console, PauseStepFreezeRecordPathAndReset) {
  Console server(kScene + " --speed 5 --seed 3");
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  c.Subscribe(1, ids["/frame"]);
  c.Subscribe(2, ids["/console"]);
  ASSERT_TRUE(c.WaitForMessage(2));
  c.Advertise();

  // Commands out of their mode are refused, in words.
  c.Command({{"cmd", "step"}});
  auto s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("paused"), std::string::npos);
  c.Command({{"cmd", "drive"}, {"v", 0.1}, {"omega", 0}});
  s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("manual"), std::string::npos);
  c.Command({{"cmd", "seek"}, {"frame", 3}});
  ASSERT_TRUE(c.WaitForOp("status").has_value());
  c.Command({{"cmd", "nosuch"}});
  s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("unknown command"), std::string::npos);

  // Pause: decisions keep coming, the step answers.
  c.Command({{"cmd", "pause"}, {"on", true}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return st["paused"] == true; }));
  ASSERT_TRUE(c.WaitForMessage(1, [](const json& f) { return !f["decision"]["status"].get<std::string>().empty(); }));
  c.Command({{"cmd", "step"}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return EchoContains(st, "step: the next decision"); }));
  c.Command({{"cmd", "pause"}, {"on", false}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return st["paused"] == false; }));

  // Freeze: no frames while frozen; they resume after.
  c.Command({{"cmd", "freeze"}, {"on", true}});
  const auto frozen = c.WaitForMessage(2, [](const json& st) { return st["frozen"] == true; });
  ASSERT_TRUE(frozen.has_value());
  const int64_t at = (*frozen)["frame_count"].get<int64_t>();
  EXPECT_FALSE(c.WaitForMessage(
                    1, [&](const json& f) { return f["frame"].get<int64_t>() > at; }, 1.0)
                   .has_value());
  c.Command({{"cmd", "freeze"}, {"on", false}});
  ASSERT_TRUE(c.WaitForMessage(1, [&](const json& f) { return f["frame"].get<int64_t>() > at; }));

  // Record every tick while the display drops frames; the file has every one.
  const std::string recording = Temp("console-record.mcap");
  c.Command({{"cmd", "record"}, {"on", true}, {"file", InOutDir(recording)}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return st["recording"] == true; }));
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return st["recorded_frames"].get<int>() >= 60; }));
  c.Command({{"cmd", "record"}, {"on", false}});
  const auto stopped = c.WaitForMessage(2, [](const json& st) { return st["recording"] == false; });
  ASSERT_TRUE(stopped.has_value());
  const uint64_t recorded = (*stopped)["recorded_frames"].get<uint64_t>();
  auto reader = mbl::mcap::McapReader::Open(recording);
  const auto* channel = reader.FindChannel(mbl::record::kFrameTopic);
  ASSERT_NE(channel, nullptr);
  uint64_t count = 0;
  int64_t previous = -1;
  bool consecutive = true;
  reader.AllMessages(
      [&](const mbl::mcap::Message& m) {
        const auto f = json::parse(m.data);
        consecutive = consecutive && f["frame"].get<int64_t>() == previous + 1;
        previous = f["frame"].get<int64_t>();
        ++count;
        return true;
      },
      channel->id);
  EXPECT_EQ(count, recorded);
  EXPECT_TRUE(consecutive) << "a recorded frame is missing";

  // The path so far as SVG.
  const std::string svg = Temp("console-path.svg");
  c.Command({{"cmd", "write_path"}, {"file", InOutDir(svg)}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return EchoContains(st, "wrote the path"); }));
  const std::string text = ReadAll(svg);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("<polyline"), std::string::npos);

  // Manual actions: a known one sets an interim goal, an unknown one is refused.
  c.Command({{"cmd", "manual"}, {"on", true}});
  c.Command({{"cmd", "action"}, {"name", "RL90"}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return EchoContains(st, "action RL90"); }));
  ASSERT_TRUE(c.WaitForMessage(1, [](const json& f) { return f["interim"]["action"] == "RL90"; }));
  c.Command({{"cmd", "action"}, {"name", "XX"}});
  s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("unknown action"), std::string::npos);

  // Reset: back to the first frame.
  c.Command({{"cmd", "reset"}});
  ASSERT_TRUE(c.WaitForMessage(1, [](const json& f) { return f["frame"].get<int64_t>() < 3; }));
  EXPECT_EQ(server.Stop(), 0);
}

TEST(Console, ManualDrivingWhileRecordingIsADemonstration) {
  Console server(kScene + " --speed 2 --seed 3");
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  c.Subscribe(1, ids["/frame"]);
  c.Subscribe(2, ids["/console"]);
  ASSERT_TRUE(c.WaitForMessage(2));
  c.Advertise();
  const std::string recording = Temp("console-demo.mcap");
  const std::string demos = recording.substr(0, recording.size() - 5) + ".demos";
  c.Command({{"cmd", "record"}, {"on", true}, {"file", InOutDir(recording)}});
  c.Command({{"cmd", "manual"}, {"on", true}});
  c.Command({{"cmd", "action"}, {"name", "SC"}});  // a point goal a step ahead
  const auto done = c.WaitForMessage(2, [](const json& st) { return EchoContains(st, "action SC"); });
  ASSERT_TRUE(done.has_value());
  ASSERT_TRUE(EchoContains(*done, "action SC: done")) << done->dump();
  c.Command({{"cmd", "drive"}, {"v", 0.2}, {"omega", 0.1}});
  ASSERT_TRUE(c.WaitForMessage(2, [](const json& st) { return EchoContains(st, "drive v=0.20"); }));
  const auto start = c.WaitForMessage(1);
  ASSERT_TRUE(start.has_value());
  const double t0 = (*start)["t"].get<double>();
  ASSERT_TRUE(c.WaitForMessage(1, [&](const json& f) { return f["t"].get<double>() > t0 + 0.8; }));
  c.Command({{"cmd", "record"}, {"on", false}});
  const auto stopped = c.WaitForMessage(2, [](const json& st) { return st["recording"] == false; });
  ASSERT_TRUE(stopped.has_value());
  EXPECT_TRUE(EchoContains(*stopped, "demonstration steps")) << stopped->dump();
  const std::string text = ReadAll(demos);
  EXPECT_EQ(text.rfind("mbl-demos 1", 0), 0u) << text;
  EXPECT_NE(text.find(" 0.200000 0.100000 "), std::string::npos) << text;
  EXPECT_EQ(server.Stop(), 0);
}

TEST(Console, TheLearnedDriversQTableIsInTheState) {
  const std::string table = Temp("console-q.q");
  ASSERT_EQ(mbl::test::RunMbl("learn --qtable " + table + " --steps 2000").code, 0);
  Console server(kScene + " --speed 5 --driver learned --qtable " + table);
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "live");
  c.Subscribe(1, ids["/console"]);
  const auto state = c.WaitForMessage(1);
  ASSERT_TRUE(state.has_value());
  const json& q = (*state)["qtable"];
  ASSERT_TRUE(q.is_object()) << q;
  ASSERT_EQ(q["states"].size(), q["rings"].get<size_t>() * q["sectors"].get<size_t>());
  for (const auto& st : q["states"]) {
    ASSERT_TRUE(st["x"].is_number() && st["y"].is_number() && st["value"].is_number());
    ASSERT_TRUE(st["next"].is_null() || st["next"].get<size_t>() < q["states"].size());
  }
  EXPECT_EQ(server.Stop(), 0);
}

TEST(Console, ReplaySeeksToARecordedFrame) {
  const std::string recording = Temp("console-replay.mcap");
  const auto run = mbl::test::RunMbl("run " + kScene + " --time-limit 15 --seed 4 --json --record " + recording, false);
  ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out;
  // The recording's frame 300, read directly.
  auto reader = mbl::mcap::McapReader::Open(recording);
  const auto* channel = reader.FindChannel(mbl::record::kFrameTopic);
  ASSERT_NE(channel, nullptr);
  std::vector<std::string> frames;
  reader.AllMessages(
      [&](const mbl::mcap::Message& m) {
        frames.emplace_back(m.data);
        return true;
      },
      channel->id);
  ASSERT_GT(frames.size(), 400u);
  const json expected = json::parse(frames[300]);

  Console server("--replay " + recording);
  ASSERT_GT(server.Port(), 0);
  Client c(server.Port());
  ASSERT_TRUE(c.Connected());
  auto ids = Handshake(c, "replay");
  ASSERT_TRUE(ids.count("/timeline"));
  c.Subscribe(1, ids["/frame"]);
  c.Subscribe(2, ids["/console"]);
  c.Subscribe(3, ids["/map"]);
  c.Subscribe(5, ids["/camera"]);
  const auto state = c.WaitForMessage(2);
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ((*state)["mode"], "replay");
  EXPECT_EQ((*state)["frame_count"], frames.size());
  EXPECT_FALSE((*state)["rules"].empty());
  c.Advertise();
  c.Command({{"cmd", "seek"}, {"frame", 300}});
  const auto f = c.WaitForMessage(1, [](const json& j) { return j["frame"] == 300; });
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ((*f)["decision"]["chosen"], expected["decision"]["chosen"]);
  EXPECT_EQ((*f)["decision"]["status"], expected["decision"]["status"]);
  EXPECT_TRUE(f->contains("wall_time_ms"));
  ASSERT_TRUE(c.WaitForMessage(3, [&](const json& m) { return m.contains("ranges"); }));
  // The recording keeps the camera's view and its noise draws in the frame; the page gets the
  // pixels the robot saw, as a RawImage: those a recording of the same run keeps raw.
  const auto camera = c.WaitForMessage(5, [&](const json& m) { return m["timestamp"]["sec"].is_number(); });
  ASSERT_TRUE(camera.has_value());
  EXPECT_EQ((*camera)["encoding"], "rgb8");
  EXPECT_EQ((*camera)["width"], 160);
  const std::string raw_recording = Temp("console-replay-raw.mcap");
  ASSERT_EQ(mbl::test::RunMbl(
                "run " + kScene + " --time-limit 15 --seed 4 --record-camera raw --record " + raw_recording, false)
                .code,
            run.code);
  const auto raw = mbl::mcap::McapReader::Open(raw_recording);
  const uint64_t shown =
      (*camera)["timestamp"]["sec"].get<uint64_t>() * 1000000000ull + (*camera)["timestamp"]["nsec"].get<uint64_t>();
  std::optional<std::string> seen;
  raw.AllMessages(
      [&](const mbl::mcap::Message& m) {
        const auto image = mbl::record::Ros2ImageFromCdr(m.data);
        if (image && std::llabs(static_cast<int64_t>(m.log_time - shown)) < 1000) seen = std::string(image->pixels);
        return true;
      },
      raw.FindChannel(mbl::record::kCameraTopic)->id);
  ASSERT_TRUE(seen.has_value()) << "no raw image at " << shown;
  EXPECT_TRUE(mbl::record::Base64Decode((*camera)["data"].get<std::string>()) == *seen)
      << "the replayed camera is not what the robot saw";
  // And its edges, found again in those pixels: those the raw recording keeps.
  c.Subscribe(6, ids["/edges"]);
  const auto edges = c.WaitForMessage(6, [&](const json& m) { return m["encoding"] == "mono8"; });
  ASSERT_TRUE(edges.has_value());
  std::optional<std::string> raw_edges;
  raw.AllMessages(
      [&](const mbl::mcap::Message& m) {
        const auto image = mbl::record::Ros2ImageFromCdr(m.data);
        if (image && m.log_time == shown) raw_edges = std::string(image->pixels);
        return true;
      },
      raw.FindChannel(mbl::record::kEdgesTopic)->id);
  ASSERT_TRUE(raw_edges.has_value());
  EXPECT_TRUE(mbl::record::Base64Decode((*edges)["data"].get<std::string>()) == *raw_edges);

  c.Subscribe(4, ids["/timeline"]);
  const auto timeline = c.WaitForMessage(4);
  ASSERT_TRUE(timeline.has_value());
  EXPECT_EQ((*timeline)["frames"], frames.size());
  EXPECT_EQ((*timeline)["offset"], 0);
  EXPECT_EQ((*timeline)["status"][300], expected["decision"]["status"]);
  EXPECT_EQ((*timeline)["chosen"][300], expected["decision"]["chosen"]);

  c.Command({{"cmd", "seek"}, {"frame", 1000000}});
  const auto s = c.WaitForOp("status");
  ASSERT_TRUE(s.has_value());
  EXPECT_NE((*s)["message"].get<std::string>().find("no frame"), std::string::npos);
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
