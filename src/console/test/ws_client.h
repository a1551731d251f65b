#pragma once
// A Foxglove WebSocket client for tests, on civetweb's client API: messages are queued as they
// arrive and waited for by predicate.
#include <civetweb.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace mbl::test {

struct Received {
  int opcode = 0;
  std::string data;
};

/// The handshake a Foxglove client sends; tests of the server's checks change a part of it.
struct Handshake {
  std::string path = "/";
  std::string origin;                                 ///< "" = no Origin header (not a browser)
  std::string subprotocol = "foxglove.websocket.v1";  ///< "" = none offered
};
inline Handshake WithPath(std::string path) {
  Handshake h;
  h.path = std::move(path);
  return h;
}
inline Handshake WithOrigin(std::string origin) {
  Handshake h;
  h.origin = std::move(origin);
  return h;
}
inline Handshake WithSubprotocol(std::string subprotocol) {
  Handshake h;
  h.subprotocol = std::move(subprotocol);
  return h;
}

/// A Foxglove WebSocket client on civetweb's client API.
class Client {
 public:
  explicit Client(int port, const Handshake& h = Handshake()) {
    mg_init_library(0);
    char error[256] = "";
    // civetweb 1.15's client has no subprotocol argument; its extensions header line carries one.
    const std::string extensions =
        "x-none" + (h.subprotocol.empty() ? "" : "\r\nSec-WebSocket-Protocol: " + h.subprotocol);
    conn_ = mg_connect_websocket_client_extensions("127.0.0.1", port, 0, error, sizeof error, h.path.c_str(),
                                                   h.origin.empty() ? nullptr : h.origin.c_str(), extensions.c_str(),
                                                   &Client::OnData, &Client::OnClose, this);
    error_ = error;
  }
  ~Client() {
    if (conn_) mg_close_connection(conn_);
  }
  bool Connected() const { return conn_ != nullptr; }
  const std::string& Error() const { return error_; }

  void SendText(const std::string& text) {
    mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
  }
  void SendBinary(const std::string& bytes) {
    mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_BINARY, bytes.data(), bytes.size());
  }
  /// A client message on client channel 1 (/command, advertised by Advertise()).
  void Command(const nlohmann::json& command) {
    std::string bytes(1, '\x01');
    bytes += std::string("\x01\x00\x00\x00", 4);
    bytes += command.dump();
    SendBinary(bytes);
  }
  void Advertise() {
    SendText(nlohmann::json{
        {"op", "advertise"},
        {"channels", {{{"id", 1}, {"topic", "/command"}, {"encoding", "json"}, {"schemaName", "mbl.Command"}}}}}
                 .dump());
  }
  void Subscribe(uint32_t subscription, uint32_t channel) {
    SendText(nlohmann::json{{"op", "subscribe"}, {"subscriptions", {{{"id", subscription}, {"channelId", channel}}}}}
                 .dump());
  }

  /// Waits (up to `seconds`) for a message `accept` takes; it and the messages before it are consumed.
  std::optional<Received> WaitFor(const std::function<bool(const Received&)>& accept, double seconds = 20) {
    std::unique_lock lock(mutex_);
    const auto deadline =
        std::chrono::steady_clock::now() +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
    while (true) {
      while (!queue_.empty()) {
        Received r = std::move(queue_.front());
        queue_.pop_front();
        if (accept(r)) return r;
      }
      if (closed_ || cv_.wait_until(lock, deadline) == std::cv_status::timeout) {
        if (queue_.empty()) return std::nullopt;
      }
    }
  }
  /// The next text message with this op.
  std::optional<nlohmann::json> WaitForOp(const std::string& op, double seconds = 20) {
    nlohmann::json out;
    const auto r = WaitFor(
        [&](const Received& m) {
          if (m.opcode != MG_WEBSOCKET_OPCODE_TEXT) return false;
          out = nlohmann::json::parse(m.data, nullptr, false);
          return !out.is_discarded() && out.value("op", "") == op;
        },
        seconds);
    if (!r) return std::nullopt;
    return out;
  }
  /// The next message data of a subscription whose JSON payload `accept` takes.
  std::optional<nlohmann::json> WaitForMessage(uint32_t subscription,
                                               const std::function<bool(const nlohmann::json&)>& accept = {},
                                               double seconds = 20, uint64_t* time_ns = nullptr) {
    nlohmann::json out;
    const auto r = WaitFor(
        [&](const Received& m) {
          if (m.opcode != MG_WEBSOCKET_OPCODE_BINARY || m.data.size() < 13 || m.data[0] != 0x01) return false;
          uint32_t sub = 0;
          std::memcpy(&sub, m.data.data() + 1, 4);
          if (sub != subscription) return false;
          out = nlohmann::json::parse(m.data.substr(13), nullptr, false);
          if (out.is_discarded() || (accept && !accept(out))) return false;
          if (time_ns) std::memcpy(time_ns, m.data.data() + 5, 8);
          return true;
        },
        seconds);
    if (!r) return std::nullopt;
    return out;
  }

 private:
  static int OnData(mg_connection*, int bits, char* data, size_t size, void* self) {
    auto* c = static_cast<Client*>(self);
    std::lock_guard lock(c->mutex_);
    c->queue_.push_back({bits & 0x0f, std::string(data, size)});
    c->cv_.notify_all();
    return 1;
  }
  static void OnClose(const mg_connection*, void* self) {
    auto* c = static_cast<Client*>(self);
    std::lock_guard lock(c->mutex_);
    c->closed_ = true;
    c->cv_.notify_all();
  }

  mg_connection* conn_ = nullptr;
  std::string error_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Received> queue_;
  bool closed_ = false;
};

}  // namespace mbl::test
