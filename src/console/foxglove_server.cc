#include "console/foxglove_server.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"

namespace mbl::console {

namespace {

constexpr int kText = MG_WEBSOCKET_OPCODE_TEXT;
constexpr int kBinary = MG_WEBSOCKET_OPCODE_BINARY;

const char* kSubprotocols[] = {"foxglove.websocket.v1", "foxglove.sdk.v1"};

void PutU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutU64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint32_t GetU32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(b[at + i])) << (8 * i);
  return v;
}

std::string MessageData(uint32_t subscription, uint64_t time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(0x01);
  PutU32(out, subscription);
  PutU64(out, time_ns);
  out.append(payload);
  return out;
}

const char* kBuildPage =
    "<!DOCTYPE html><html><head><meta charset='utf-8'><title>MBL console</title></head><body>"
    "<h1>MBL console</h1><p>The console server is running, but the web page is not built.</p>"
    "<p>Build it with <code>cd web &amp;&amp; npm ci &amp;&amp; npm run build</code> (or pass "
    "<code>--web-dir DIR</code>), then reload. Foxglove or Lichtblick can connect to this port's "
    "WebSocket now (Foxglove WebSocket protocol v1).</p></body></html>";

// "host:port" for a URL (IPv6 in brackets).
std::string HostPort(const std::string& host, int port) {
  return (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// Whether a Sec-WebSocket-Protocol header offers one of ours.
bool OffersSubprotocol(const char* header) {
  if (!header) return false;
  std::string_view offered(header);
  while (!offered.empty()) {
    const size_t comma = offered.find(',');
    std::string_view item = offered.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    for (const char* ours : kSubprotocols) {
      if (item == ours) return true;
    }
    if (comma == std::string_view::npos) break;
    offered.remove_prefix(comma + 1);
  }
  return false;
}

// Compares in time independent of where the strings differ (the token is a secret).
bool SameSecret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string RandomToken() {
  std::random_device rd;
  std::string token;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(rd()));
    token += part;
  }
  return token;
}

}  // namespace

bool IsLoopback(const std::string& bind) {
  if (bind == "localhost" || bind == "::1") return true;
  in_addr v4{};
  return inet_pton(AF_INET, bind.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
}

void CheckBindAddress(const std::string& bind) {
  in_addr v4{};
  in6_addr v6{};
  if (bind == "localhost" || inet_pton(AF_INET, bind.c_str(), &v4) == 1 || inet_pton(AF_INET6, bind.c_str(), &v6) == 1)
    return;
  throw InputError({"--bind", 0, 0},
                   "expected an IPv4 address (four numbers 0..255, e.g. 127.0.0.1), an IPv6 address or "
                   "'localhost', got '" +
                       bind + "'");
}

struct FoxgloveServer::Client {
  uint64_t id = 0;
  mg_connection* conn = nullptr;
  std::map<uint32_t, uint32_t> subscriptions;                               // subscription id -> channel id
  std::map<uint32_t, std::pair<std::string, std::string>> client_channels;  // id -> topic, encoding
  std::deque<Outgoing> queue;
  std::condition_variable wake;  // its writer: work, close or stop
  std::thread writer;
  bool closed = false;
  bool broken = false;  // a write failed: nothing more is written
  uint64_t dropped = 0;
};

FoxgloveServer::FoxgloveServer(ServerOptions options) : options_(std::move(options)) {
  std::random_device rd;
  session_id_ = std::to_string(rd()) + std::to_string(rd());
}

FoxgloveServer::~FoxgloveServer() { Stop(); }

uint32_t FoxgloveServer::AddChannel(ChannelInfo channel) {
  channels_.push_back(std::move(channel));
  return static_cast<uint32_t>(channels_.size());
}

void FoxgloveServer::Start() {
  static const unsigned init = mg_init_library(0);
  (void)init;
  CheckBindAddress(options_.bind);
  // Beyond loopback anyone on the network could drive the robot: a token, as notebook servers do.
  if (options_.token.empty() && !IsLoopback(options_.bind)) options_.token = RandomToken();
  const std::string address = HostPort(options_.bind == "localhost" ? "127.0.0.1" : options_.bind, options_.port);
  const bool have_web = !options_.web_dir.empty() && std::filesystem::is_regular_file(options_.web_dir + "/index.html");
  const std::string threads = std::to_string(options_.threads);
  std::vector<const char*> opts = {
      "listening_ports",      address.c_str(), "num_threads", threads.c_str(), "enable_websocket_ping_pong", "yes",
      "websocket_timeout_ms", "30000"};
  if (have_web) {
    opts.push_back("document_root");
    opts.push_back(options_.web_dir.c_str());
    opts.push_back("enable_directory_listing");
    opts.push_back("no");
  }
  opts.push_back(nullptr);
  mg_callbacks callbacks{};
  callbacks.log_message = [](const mg_connection*, const char*) { return 1; };  // quiet
  context_ = mg_start(&callbacks, this, opts.data());
  if (!context_) throw InputError({"--bind/--port", 0, 0}, "cannot listen on " + address + " (port in use?)");
  mg_server_port ports[4]{};
  const int n = mg_get_server_ports(context_, 4, ports);
  port_ = n > 0 ? ports[0].port : options_.port;
  if (!have_web) mg_set_request_handler(context_, "/", &FoxgloveServer::Page, this);
  static mg_websocket_subprotocols subprotocols{2, kSubprotocols};
  mg_set_websocket_handler_with_subprotocols(context_, "/", &subprotocols, &FoxgloveServer::Connect,
                                             &FoxgloveServer::Ready, &FoxgloveServer::Data, &FoxgloveServer::Close,
                                             this);
}

void FoxgloveServer::Stop() {
  {
    std::lock_guard lock(mutex_);
    if (stop_) return;
    stop_ = true;
    for (auto& [id, client] : clients_) client->wake.notify_all();
  }
  if (context_) {
    // civetweb's listener polls with a 2 s timeout before it sees the stop flag; a connection
    // to it wakes it at once (shutdown in milliseconds, not seconds).
    std::atomic<bool> stopped{false};
    std::thread waker([this, &stopped] {
      in_addr address{};
      const std::string host = options_.bind == "0.0.0.0" || options_.bind == "localhost" ? "127.0.0.1" : options_.bind;
      if (inet_pton(AF_INET, host.c_str(), &address) != 1) return;
      for (int i = 0; i < 100 && !stopped; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        if (fd < 0) return;
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<uint16_t>(port_));
        a.sin_addr = address;
        (void)connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);  // only to wake the poll: failure is fine
        close(fd);
      }
    });
    mg_stop(context_);  // closes connections (their close handlers join the writers)
    stopped = true;
    waker.join();
  }
  context_ = nullptr;
  std::vector<std::thread> left;
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, client] : clients_) {
      if (client->writer.joinable()) left.push_back(std::move(client->writer));
    }
    clients_.clear();
  }
  for (std::thread& t : left) t.join();
}

int FoxgloveServer::Page(mg_connection* conn, void*) {
  const mg_request_info* info = mg_get_request_info(conn);
  const std::string uri = info && info->local_uri ? info->local_uri : "/";
  if (uri != "/" && uri != "/index.html") {
    mg_send_http_error(conn, 404, "%s", "Not found (the web page is not built: cd web && npm ci && npm run build)");
    return 404;
  }
  const size_t length = std::strlen(kBuildPage);
  mg_printf(conn,
            "HTTP/1.1 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nConnection: close\r\n\r\n",
            length);
  mg_write(conn, kBuildPage, length);
  return 200;
}

std::string FoxgloveServer::Url() const {
  const std::string host = options_.bind == "0.0.0.0" ? "127.0.0.1" : options_.bind == "::" ? "::1" : options_.bind;
  return "http://" + HostPort(host, port_) + "/" + (options_.token.empty() ? "" : "?token=" + options_.token);
}

std::string FoxgloveServer::Refusal(const mg_connection* conn) const {
  if (!OffersSubprotocol(mg_get_header(conn, "Sec-WebSocket-Protocol"))) {
    return "no Foxglove subprotocol offered (Sec-WebSocket-Protocol: foxglove.websocket.v1 or foxglove.sdk.v1)";
  }
  // Browsers send the page's origin with every WebSocket: only the console's own page (on a
  // loopback name, so a DNS-rebound name is refused too) and --allow-origin ones may connect.
  if (const char* origin = mg_get_header(conn, "Origin")) {
    const std::string o(origin);
    std::vector<std::string> own;
    for (const char* host : {"127.0.0.1", "localhost", "::1"}) own.push_back("http://" + HostPort(host, port_));
    if (!IsLoopback(options_.bind)) {
      // Beyond loopback the token guards the door; the page is wherever it was loaded from.
      if (const char* host = mg_get_header(conn, "Host")) own.push_back(std::string("http://") + host);
    }
    const bool allowed =
        std::find(own.begin(), own.end(), o) != own.end() ||
        std::find(options_.allow_origins.begin(), options_.allow_origins.end(), o) != options_.allow_origins.end();
    if (!allowed) return "origin '" + o + "' is not the console's own (allow it with --allow-origin " + o + ")";
  }
  if (!options_.token.empty()) {
    const mg_request_info* info = mg_get_request_info(conn);
    char given[128] = "";
    const char* query = info && info->query_string ? info->query_string : "";
    const int n = mg_get_var(query, std::strlen(query), "token", given, sizeof given);
    if (n <= 0 || !SameSecret(std::string_view(given, static_cast<size_t>(n)), options_.token)) {
      return "missing or wrong token (open the URL the server printed, with its ?token=...)";
    }
  }
  return "";
}

int FoxgloveServer::Connect(const mg_connection* conn, void* self) {
  auto* s = static_cast<FoxgloveServer*>(self);
  {
    std::lock_guard lock(s->mutex_);
    if (s->stop_) return 1;
  }
  const std::string refusal = s->Refusal(conn);
  if (refusal.empty()) return 0;  // 0 accepts
  std::cerr << "mbl console: refused a WebSocket: " << refusal << "\n";
  return 1;
}

void FoxgloveServer::Ready(mg_connection* conn, void* self) {
  auto* s = static_cast<FoxgloveServer*>(self);
  auto client = std::make_shared<Client>();
  client->conn = conn;
  nlohmann::json info = {{"op", "serverInfo"},
                         {"name", s->options_.name},
                         {"capabilities", {"clientPublish", "time"}},
                         {"supportedEncodings", {"json"}},
                         {"metadata", nlohmann::json::parse(s->options_.metadata_json, nullptr, false)},
                         {"sessionId", s->session_id_}};
  if (info["metadata"].is_discarded() || !info["metadata"].is_object()) info["metadata"] = nlohmann::json::object();
  nlohmann::json channels = nlohmann::json::array();
  for (size_t i = 0; i < s->channels_.size(); ++i) {
    const ChannelInfo& c = s->channels_[i];
    channels.push_back({{"id", i + 1},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", "jsonschema"}});
  }
  const nlohmann::json advertise = {{"op", "advertise"}, {"channels", channels}};
  std::lock_guard lock(s->mutex_);
  client->id = s->next_client_++;
  mg_set_user_connection_data(conn, client.get());
  s->clients_[client->id] = client;
  s->Enqueue(*client, {kText, info.dump()}, false);
  s->Enqueue(*client, {kText, advertise.dump()}, false);
  client->writer = std::thread([s, client] { s->WriterLoop(*client); });
}

int FoxgloveServer::Data(mg_connection* conn, int bits, char* data, size_t size, void* self) {
  auto* s = static_cast<FoxgloveServer*>(self);
  auto* client = static_cast<Client*>(mg_get_user_connection_data(conn));
  const int opcode = bits & 0x0f;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (!client || (opcode != kText && opcode != kBinary)) return 1;  // ping, pong, continuation
  if (size > kMaxClientMessageBytes) {
    std::lock_guard lock(s->mutex_);
    s->Status(*client, 2,
              "message of " + std::to_string(size) + " bytes refused: at most " +
                  std::to_string(kMaxClientMessageBytes) + " (the connection is closed)");
    return 0;  // closes the connection
  }
  const std::string_view bytes(data, size);
  if (opcode == kText) {
    s->HandleText(*client, bytes);
  } else {
    s->HandleBinary(*client, bytes);
  }
  return 1;
}

void FoxgloveServer::Close(const mg_connection* conn, void* self) {
  auto* s = static_cast<FoxgloveServer*>(self);
  auto* client = static_cast<Client*>(mg_get_user_connection_data(conn));
  if (!client) return;
  std::thread writer;
  {
    std::lock_guard lock(s->mutex_);
    client->closed = true;
    client->wake.notify_all();
    writer = std::move(client->writer);
    s->clients_.erase(client->id);  // the writer holds the client until it ends
  }
  // The connection is freed after this returns: the writer must be done with it.
  if (writer.joinable()) writer.join();
}

void FoxgloveServer::HandleText(Client& client, std::string_view text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  std::unique_lock lock(mutex_);
  if (j.is_discarded() || !j.is_object()) return Status(client, 2, "malformed message: not a JSON object");
  if (!j.contains("op") || !j["op"].is_string()) return Status(client, 2, "malformed message: no \"op\"");
  const std::string op = j["op"];
  try {
    if (op == "subscribe") {
      std::vector<uint32_t> subscribed;
      for (const auto& sub : j.at("subscriptions")) {
        const uint32_t id = sub.at("id").get<uint32_t>();
        const uint32_t channel = sub.at("channelId").get<uint32_t>();
        if (channel < 1 || channel > channels_.size()) {
          Status(client, 2, "subscribe: no channel " + std::to_string(channel));
          continue;
        }
        if (client.subscriptions.count(id)) {
          Status(client, 2, "subscribe: subscription id " + std::to_string(id) + " is in use");
          continue;
        }
        client.subscriptions[id] = channel;
        subscribed.push_back(channel);
      }
      const uint64_t id = client.id;
      const auto handler = on_subscribe_;
      lock.unlock();
      if (handler) {
        for (uint32_t channel : subscribed) handler(id, channel);
      }
    } else if (op == "unsubscribe") {
      for (const auto& id : j.at("subscriptionIds")) client.subscriptions.erase(id.get<uint32_t>());
    } else if (op == "advertise") {
      for (const auto& c : j.at("channels")) {
        client.client_channels[c.at("id").get<uint32_t>()] = {c.at("topic").get<std::string>(),
                                                              c.value("encoding", std::string("json"))};
      }
    } else if (op == "unadvertise") {
      for (const auto& id : j.at("channelIds")) client.client_channels.erase(id.get<uint32_t>());
    } else {
      Status(client, 2, "unsupported op '" + op + "'");
    }
  } catch (const nlohmann::json::exception& e) {
    if (!lock.owns_lock()) lock.lock();
    Status(client, 2, "malformed " + op + " message: " + e.what());
  }
}

void FoxgloveServer::HandleBinary(Client& client, std::string_view bytes) {
  std::unique_lock lock(mutex_);
  if (bytes.empty()) return Status(client, 2, "malformed binary message: empty");
  if (static_cast<uint8_t>(bytes[0]) != 0x01) {
    return Status(client, 2, "unsupported binary opcode " + std::to_string(static_cast<uint8_t>(bytes[0])));
  }
  if (bytes.size() < 5) return Status(client, 2, "malformed client message: shorter than its 5-byte header");
  const uint32_t channel = GetU32(bytes, 1);
  const auto it = client.client_channels.find(channel);
  if (it == client.client_channels.end()) {
    return Status(client, 2, "client message on channel " + std::to_string(channel) + ", which was not advertised");
  }
  ClientMessage message{client.id, it->second.first, it->second.second, std::string(bytes.substr(5))};
  const auto handler = on_message_;
  lock.unlock();
  if (handler) handler(message);
}

void FoxgloveServer::Status(Client& client, int level, const std::string& message) {
  const nlohmann::json j = {{"op", "status"}, {"level", level}, {"message", message}};
  Enqueue(client, {kText, j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)}, false);
}

void FoxgloveServer::SendStatus(uint64_t client, int level, const std::string& message) {
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(client);
  if (it != clients_.end()) Status(*it->second, level, message);
}

void FoxgloveServer::Enqueue(Client& client, Outgoing message, bool droppable) {
  if (client.closed || client.broken || stop_) return;
  if (droppable && client.queue.size() >= options_.queue) {
    ++client.dropped;
    return;
  }
  if (client.queue.size() >= 16 * options_.queue) {  // a client that reads nothing at all
    client.broken = true;
    client.queue.clear();
    return;
  }
  client.queue.push_back(std::move(message));
  client.wake.notify_one();
}

bool FoxgloveServer::HasSubscribers(uint32_t channel) const {
  std::lock_guard lock(mutex_);
  for (const auto& [id, client] : clients_) {
    for (const auto& [sub, ch] : client->subscriptions) {
      if (ch == channel) return true;
    }
  }
  return false;
}

size_t FoxgloveServer::ClientCount() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

void FoxgloveServer::Publish(uint32_t channel, uint64_t time_ns, std::string_view payload) {
  if (channel < 1 || channel > channels_.size()) return;
  const bool droppable = channels_[channel - 1].droppable;
  std::lock_guard lock(mutex_);
  for (auto& [id, client] : clients_) {
    for (const auto& [sub, ch] : client->subscriptions) {
      if (ch == channel) Enqueue(*client, {kBinary, MessageData(sub, time_ns, payload)}, droppable);
    }
  }
}

void FoxgloveServer::PublishTo(uint64_t client_id, uint32_t channel, uint64_t time_ns, std::string_view payload) {
  if (channel < 1 || channel > channels_.size()) return;
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(client_id);
  if (it == clients_.end()) return;
  for (const auto& [sub, ch] : it->second->subscriptions) {
    if (ch == channel) Enqueue(*it->second, {kBinary, MessageData(sub, time_ns, payload)}, false);
  }
}

void FoxgloveServer::BroadcastTime(uint64_t time_ns) {
  std::string message;
  message.push_back(0x02);
  PutU64(message, time_ns);
  std::lock_guard lock(mutex_);
  for (auto& [id, client] : clients_) Enqueue(*client, {kBinary, message}, true);
}

void FoxgloveServer::WriterLoop(Client& client) {
  std::unique_lock lock(mutex_);
  while (true) {
    client.wake.wait(lock, [&] { return client.closed || stop_ || (!client.queue.empty() && !client.broken); });
    if (client.closed || stop_) break;
    Outgoing message = std::move(client.queue.front());
    client.queue.pop_front();
    lock.unlock();
    const int n = mg_websocket_write(client.conn, message.opcode, message.data.data(), message.data.size());
    lock.lock();
    if (n <= 0) {
      client.broken = true;
      client.queue.clear();
    }
  }
}

}  // namespace mbl::console
