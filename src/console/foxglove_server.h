#pragma once
// FoxgloveServer: an HTTP + WebSocket server (civetweb) speaking the Foxglove WebSocket protocol
// v1 (https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md) — docs/console.md has the
// console's use of it. HTTP serves static files from a web directory (or a page saying how to
// build one); the WebSocket at "/" advertises the server's channels, handles subscribe /
// unsubscribe and client-advertised channels, and hands client messages to a callback.
//
// Threads: civetweb's worker threads run the callbacks; each client has a writer thread of this
// server that does every write to it, so a slow client delays only itself. Publish() only copies
// the message into the subscribed clients' bounded queues, so a producer (the simulation) never
// waits for the network. When a client's queue is full, droppable messages (the display's
// frames) are dropped for that client.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

struct mg_context;
struct mg_connection;

namespace mbl::console {

struct ChannelInfo {
  std::string topic;
  std::string schema_name;
  std::string schema;  ///< JSON schema text ("" for none)
  std::string encoding = "json";
  bool droppable = true;  ///< may be dropped for a slow client (false: state messages)
};

struct ServerOptions {
  std::string bind = "127.0.0.1";    ///< address to listen on: an IPv4 or IPv6 address, or "localhost"
  int port = 8765;                   ///< 0: any free port (Port() tells which)
  std::string web_dir;               ///< static files; "" or missing: a page saying how to build them
  std::string name = "mbl";          ///< serverInfo name
  std::string metadata_json = "{}";  ///< serverInfo metadata (a JSON object)
  size_t queue = 64;                 ///< messages a client's queue holds before droppable ones drop
  int threads = 8;                   ///< civetweb worker threads (one per open connection)
  /// Origins (scheme://host[:port]) whose pages may open a WebSocket besides the server's own,
  /// e.g. "https://app.foxglove.dev". Clients that send no Origin (not browsers) are not checked.
  std::vector<std::string> allow_origins;
  /// Required as `?token=...` on the WebSocket URL; "" = none. Start() makes one when the
  /// server listens beyond loopback and none was given.
  std::string token;
};

/// The largest WebSocket message a client may send (commands are a few hundred bytes); a larger
/// one closes the connection.
inline constexpr size_t kMaxClientMessageBytes = 1 << 20;

/// Whether `bind` is a loopback address (127.0.0.0/8, ::1, "localhost").
bool IsLoopback(const std::string& bind);
/// Throws InputError unless `bind` is an IPv4 address (dotted quad), an IPv6 address, or
/// "localhost".
void CheckBindAddress(const std::string& bind);

/// A message a client published on one of its advertised channels.
struct ClientMessage {
  uint64_t client = 0;
  std::string topic;
  std::string encoding;
  std::string payload;
};

class FoxgloveServer {
 public:
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer();  ///< Stop()s
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Channels are added before Start(); returns the channel id.
  uint32_t AddChannel(ChannelInfo channel);
  /// Called on a civetweb thread for every client message (keep it short: queue the work).
  void OnClientMessage(std::function<void(const ClientMessage&)> handler) { on_message_ = std::move(handler); }
  /// Called on a civetweb thread after a client subscribed to a channel.
  void OnSubscribe(std::function<void(uint64_t client, uint32_t channel)> handler) {
    on_subscribe_ = std::move(handler);
  }

  /// Listens (InputError naming the address when it cannot).
  void Start();
  /// Closes every connection and stops; idempotent.
  void Stop();
  int Port() const { return port_; }
  /// The page's URL (with the token, when there is one).
  std::string Url() const;
  const ServerOptions& Options() const { return options_; }

  /// Whether any client subscribes to the channel.
  bool HasSubscribers(uint32_t channel) const;
  /// Sends a message to every subscriber of the channel (`time_ns`: the log time).
  void Publish(uint32_t channel, uint64_t time_ns, std::string_view payload);
  /// Sends a message to one client's subscriptions of the channel.
  void PublishTo(uint64_t client, uint32_t channel, uint64_t time_ns, std::string_view payload);
  /// The binary `time` message to every client.
  void BroadcastTime(uint64_t time_ns);
  /// A `status` message (level 0 info, 1 warning, 2 error) to one client.
  void SendStatus(uint64_t client, int level, const std::string& message);
  /// Connected clients.
  size_t ClientCount() const;

 private:
  struct Outgoing {
    int opcode = 0;  // websocket opcode: 1 text, 2 binary
    std::string data;
  };
  struct Client;
  static int Connect(const mg_connection* conn, void* self);
  /// Why a WebSocket handshake is refused ("" = accepted): origin, subprotocol, token.
  std::string Refusal(const mg_connection* conn) const;
  static void Ready(mg_connection* conn, void* self);
  static int Data(mg_connection* conn, int bits, char* data, size_t size, void* self);
  static void Close(const mg_connection* conn, void* self);
  static int Page(mg_connection* conn, void* self);

  void HandleText(Client& client, std::string_view text);
  void HandleBinary(Client& client, std::string_view bytes);
  void Enqueue(Client& client, Outgoing message, bool droppable);      // mutex_ held
  void Status(Client& client, int level, const std::string& message);  // mutex_ held
  void WriterLoop(Client& client);

  ServerOptions options_;
  std::vector<ChannelInfo> channels_;  // index = id - 1
  std::function<void(const ClientMessage&)> on_message_;
  std::function<void(uint64_t, uint32_t)> on_subscribe_;
  mg_context* context_ = nullptr;
  int port_ = 0;
  std::string session_id_;

  mutable std::mutex mutex_;
  std::map<uint64_t, std::shared_ptr<Client>> clients_;
  uint64_t next_client_ = 1;
  bool stop_ = false;
};

}  // namespace mbl::console
