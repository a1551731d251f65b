#pragma once
// `mbl console`: the sessions behind the console server (src/console). A live session runs the
// navigation goal-module in a scene on the calling thread and applies the operator's commands
// between ticks; a replay session serves a recording's frames. Commands arrive on civetweb's
// threads and are queued; the simulation never waits for the network (FoxgloveServer::Publish
// only queues), and the display gets the latest frame at most `display_hz` times a second.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "app/run_scene.h"
#include "app/scene_args.h"
#include "console/console_protocol.h"
#include "console/foxglove_server.h"

namespace mbl::app {

struct ConsoleSettings {
  double display_hz = 10;         ///< most frames a second sent to the display
  std::function<void()> started;  ///< called once the server listens (prints the URL)
  /// Learning mode (dissertation 3.2): tables/learning.mbt in an empty world, the learning
  /// driver Q-learns as it drives; the Q window shows the table as it learns, Save Q table
  /// writes it (to RunOptions::qtable by default).
  bool learn = false;
  /// Every file the operator names in a command (record, write_path, save, qtable_save) is
  /// written inside this directory: relative names only, no "..", no way out by a symlink.
  std::string out_dir = ".";
};

/// `out_dir` / `name`, or std::invalid_argument saying why `name` may not be written.
std::string ConfinedPath(const std::string& out_dir, const std::string& name);

/// What a session shares with the server's threads: the queue of commands and the latest
/// messages for clients that subscribe later.
class SessionMailbox {
 public:
  void Post(console::ClientMessage message);
  /// Waits until a message arrives, `stop` holds or `deadline` passes; then takes all messages.
  std::deque<console::ClientMessage> Take(std::chrono::steady_clock::time_point deadline,
                                          const std::function<bool()>& stop);
  void Wake();

  /// Latest message per channel (sent to a client when it subscribes).
  void Keep(uint32_t channel, uint64_t time_ns, std::string payload);
  bool Latest(uint32_t channel, uint64_t& time_ns, std::string& payload) const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<console::ClientMessage> queue_;
  std::map<uint32_t, std::pair<uint64_t, std::string>> latest_;
};

/// The envelope of an operator command, the same in both sessions: refuses messages on other
/// topics, parses the payload and runs `execute`; an exception from either becomes an echo line
/// "error: CMD: ..." and a status to the sender. Returns false for a message on another topic.
bool HandleCommand(console::FoxgloveServer& server, console::EchoBox& echo, const console::ClientMessage& m,
                   const std::function<void(const console::CommandArgs&)>& execute);

/// Stops the server when it goes (declared after a session, so no callback outlives it).
struct StopServer {
  console::FoxgloveServer& server;
  ~StopServer();
};

/// Runs a live console until `stop` returns true (checked at least every 50 ms).
void RunLiveConsole(console::FoxgloveServer& server, const SceneArgs& scene, const WorldModel& world,
                    const RunOptions& options, const ConsoleSettings& settings, const std::function<bool()>& stop);

/// Serves a recording until `stop` returns true.
void RunReplayConsole(console::FoxgloveServer& server, const std::string& recording, const ConsoleSettings& settings,
                      const std::function<bool()>& stop);

}  // namespace mbl::app
