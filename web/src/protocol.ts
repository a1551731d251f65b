// A Foxglove WebSocket protocol v1 client, just what the console needs (docs/console.md):
// serverInfo, advertise/unadvertise, subscribe, binary message data and time, status, and the
// client channel /command (client advertise + publish).

export interface ServerInfo {
  op: "serverInfo";
  name: string;
  capabilities: string[];
  supportedEncodings?: string[];
  metadata?: Record<string, string>;
  sessionId?: string;
}

export interface Channel {
  id: number;
  topic: string;
  encoding: string;
  schemaName: string;
  schema?: string;
}

export interface Handlers {
  onOpen?: () => void;
  onClose?: () => void;
  onServerInfo?: (info: ServerInfo) => void;
  onAdvertise?: (channels: Channel[]) => void;
  /** A decoded message on a subscribed topic (JSON payload parsed). */
  onMessage?: (topic: string, payload: unknown, timestampNs: bigint, bytes: number) => void;
  onTime?: (ns: bigint) => void;
  onStatus?: (level: number, message: string) => void;
}

const SUBPROTOCOL = "foxglove.websocket.v1";

/**
 * The server's WebSocket URL for the page at `loc` (same host and port). A `token` in the page's
 * query is passed on: a server bound to a non-loopback address rejects WebSockets without it.
 */
export function socketUrl(loc: { protocol: string; host: string; search: string }): string {
  const scheme = loc.protocol === "https:" ? "wss" : "ws";
  const token = new URLSearchParams(loc.search).get("token");
  return `${scheme}://${loc.host || "127.0.0.1:8765"}/${token !== null ? `?token=${encodeURIComponent(token)}` : ""}`;
}
const OP_MESSAGE_DATA = 0x01;
const OP_TIME = 0x02;
const OP_CLIENT_MESSAGE = 0x01;

export class FoxgloveConnection {
  private ws: WebSocket | null = null;
  private channels = new Map<number, Channel>(); // by channel id
  private subscriptions = new Map<number, number>(); // subscription id -> channel id
  private subscribedChannels = new Set<number>();
  private nextSubscription = 1;
  private commandChannel = 1;
  private commandAdvertised = false;
  private closedByUser = false;
  private readonly decoder = new TextDecoder();
  private readonly encoder = new TextEncoder();
  serverInfo: ServerInfo | null = null;

  constructor(
    private readonly url: string,
    private readonly topics: string[],
    private readonly handlers: Handlers,
  ) {}

  connect(): void {
    this.closedByUser = false;
    const ws = new WebSocket(this.url, [SUBPROTOCOL]);
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onopen = () => {
      this.advertiseCommand();
      this.handlers.onOpen?.();
    };
    ws.onclose = () => {
      this.reset();
      this.handlers.onClose?.();
      if (!this.closedByUser) setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (ev: MessageEvent) => {
      if (typeof ev.data === "string") this.onText(ev.data);
      else this.onBinary(ev.data as ArrayBuffer);
    };
  }

  close(): void {
    this.closedByUser = true;
    this.ws?.close();
  }

  get connected(): boolean {
    return this.ws?.readyState === WebSocket.OPEN;
  }

  /** Topics advertised by the server. */
  hasTopic(topic: string): boolean {
    for (const c of this.channels.values()) if (c.topic === topic) return true;
    return false;
  }

  /** Publishes one command object on the client channel /command. */
  publish(obj: unknown): boolean {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return false;
    if (!this.commandAdvertised) this.advertiseCommand();
    const payload = this.encoder.encode(JSON.stringify(obj));
    const buf = new Uint8Array(5 + payload.length);
    const view = new DataView(buf.buffer);
    view.setUint8(0, OP_CLIENT_MESSAGE);
    view.setUint32(1, this.commandChannel, true);
    buf.set(payload, 5);
    this.ws.send(buf);
    return true;
  }

  subscribeTopic(topic: string): void {
    for (const c of this.channels.values()) if (c.topic === topic) this.subscribe(c.id);
  }

  private reset(): void {
    this.channels.clear();
    this.subscriptions.clear();
    this.subscribedChannels.clear();
    this.commandAdvertised = false;
    this.ws = null;
  }

  private sendJson(obj: unknown): void {
    if (this.ws && this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(obj));
  }

  private advertiseCommand(): void {
    this.sendJson({
      op: "advertise",
      channels: [{ id: this.commandChannel, topic: "/command", encoding: "json", schemaName: "mbl.Command" }],
    });
    this.commandAdvertised = true;
  }

  private subscribe(channelId: number): void {
    if (this.subscribedChannels.has(channelId)) return;
    const id = this.nextSubscription++;
    this.subscriptions.set(id, channelId);
    this.subscribedChannels.add(channelId);
    this.sendJson({ op: "subscribe", subscriptions: [{ id, channelId }] });
  }

  private onText(text: string): void {
    let msg: { op?: string; [k: string]: unknown };
    try {
      msg = JSON.parse(text);
    } catch {
      return;
    }
    switch (msg.op) {
      case "serverInfo":
        this.serverInfo = msg as unknown as ServerInfo;
        this.handlers.onServerInfo?.(this.serverInfo);
        break;
      case "advertise": {
        const chans = (msg.channels as Channel[]) ?? [];
        for (const c of chans) this.channels.set(c.id, c);
        this.handlers.onAdvertise?.(chans);
        for (const c of chans) if (this.topics.includes(c.topic)) this.subscribe(c.id);
        break;
      }
      case "unadvertise": {
        const ids = (msg.channelIds as number[]) ?? [];
        for (const id of ids) {
          this.channels.delete(id);
          this.subscribedChannels.delete(id);
          for (const [sub, ch] of this.subscriptions) if (ch === id) this.subscriptions.delete(sub);
        }
        break;
      }
      case "status":
        this.handlers.onStatus?.(Number(msg.level ?? 0), String(msg.message ?? ""));
        break;
      default:
        break;
    }
  }

  private onBinary(data: ArrayBuffer): void {
    if (data.byteLength < 1) return;
    const view = new DataView(data);
    const op = view.getUint8(0);
    if (op === OP_MESSAGE_DATA && data.byteLength >= 13) {
      const sub = view.getUint32(1, true);
      const ts = view.getBigUint64(5, true);
      const channelId = this.subscriptions.get(sub);
      if (channelId === undefined) return;
      const channel = this.channels.get(channelId);
      if (!channel) return;
      const text = this.decoder.decode(new Uint8Array(data, 13));
      let payload: unknown;
      try {
        payload = JSON.parse(text);
      } catch {
        return;
      }
      this.handlers.onMessage?.(channel.topic, payload, ts, data.byteLength);
    } else if (op === OP_TIME && data.byteLength >= 9) {
      this.handlers.onTime?.(view.getBigUint64(1, true));
    }
  }
}
