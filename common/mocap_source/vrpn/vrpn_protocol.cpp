#include "mocap_source/vrpn/vrpn_protocol.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace pf::mocap_source::vrpn {

namespace {

void put_u32(std::vector<uint8_t>* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(v >> shift));
}

bool in_range(int32_t id) { return id >= 0 && id < kMaxIds; }

}  // namespace

uint32_t load_u32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

uint64_t load_u64(const uint8_t* p) { return (uint64_t{load_u32(p)} << 32) | load_u32(p + 4); }

double load_f64(const uint8_t* p) { return std::bit_cast<double>(load_u64(p)); }

std::array<uint8_t, kCookieSize> make_cookie() {
  std::array<uint8_t, kCookieSize> c{};  // zero-filled: bytes 19..23 stay '\0'
  std::memcpy(c.data(), kMagic.data(), kMagic.size());
  c[16] = ' ';
  c[17] = ' ';
  c[18] = '0';
  return c;
}

ParseError check_cookie(const uint8_t* p, size_t n, std::string* version) {
  if (n < kCookieSize) return ParseError::Truncated;
  if (version) {
    // "MM.mm" after "vrpn: ver. ", printable characters only.
    version->clear();
    for (size_t i = 11; i < 16 && p[i] >= 0x20 && p[i] < 0x7f; ++i)
      version->push_back(static_cast<char>(p[i]));
  }
  if (std::memcmp(p, kMagicMajor.data(), kMagicMajor.size()) != 0) return ParseError::BadVersion;
  if (p[18] < '0' || p[18] > '3') return ParseError::BadVersion;
  return ParseError::None;
}

ParseError parse_header(const uint8_t* p, size_t n, MessageHeader* out) {
  if (n < kHeaderSize) return ParseError::Truncated;
  MessageHeader h;
  h.length = load_u32(p);
  h.tv_sec = load_u32(p + 4);
  h.tv_usec = load_u32(p + 8);
  h.sender = static_cast<int32_t>(load_u32(p + 12));
  h.type = static_cast<int32_t>(load_u32(p + 16));
  h.sequence = load_u32(p + 20);
  if (h.length < kHeaderSize || h.length - kHeaderSize > kMaxPayload) return ParseError::BadSize;
  *out = h;
  return ParseError::None;
}

ParseError decode_description(const uint8_t* payload, size_t n, std::string* name) {
  if (n < 4) return ParseError::Truncated;
  if (n > kMaxDescriptionPayload) return ParseError::BadSize;
  const uint32_t counted = load_u32(payload);
  if (counted == 0) return ParseError::BadSize;
  if (counted > n - 4) return ParseError::HugeCount;
  const auto* text = reinterpret_cast<const char*>(payload + 4);
  const size_t len = static_cast<size_t>(std::find(text, text + counted, '\0') - text);
  if (len == 0) return ParseError::BadSize;
  name->assign(text, len);
  return ParseError::None;
}

ParseError decode_pos_quat(const uint8_t* payload, size_t n, PosQuat* out) {
  if (n < kPosQuatPayload) return ParseError::Truncated;
  if (n > kPosQuatPayload) return ParseError::BadSize;
  PosQuat q;
  q.sensor = static_cast<int32_t>(load_u32(payload));
  // payload[4..8) is alignment padding.
  for (size_t i = 0; i < 3; ++i) q.position[i] = load_f64(payload + 8 + 8 * i);
  for (size_t i = 0; i < 4; ++i) q.quat_xyzw[i] = load_f64(payload + 32 + 8 * i);
  for (double v : q.position)
    if (!std::isfinite(v)) return ParseError::NotFinite;
  for (double v : q.quat_xyzw)
    if (!std::isfinite(v)) return ParseError::NotFinite;
  *out = q;
  return ParseError::None;
}

void append_message(std::vector<uint8_t>* out, int32_t type, int32_t sender, uint32_t tv_sec,
                    uint32_t tv_usec, uint32_t sequence, const uint8_t* payload, size_t n) {
  put_u32(out, static_cast<uint32_t>(kHeaderSize + n));
  put_u32(out, tv_sec);
  put_u32(out, tv_usec);
  put_u32(out, static_cast<uint32_t>(sender));
  put_u32(out, static_cast<uint32_t>(type));
  put_u32(out, sequence);
  if (n > 0) out->insert(out->end(), payload, payload + n);
  out->resize(out->size() + (padded(n) - n), 0);
}

void append_description(std::vector<uint8_t>* out, int32_t system_type, int32_t id, std::string_view name,
                        uint32_t tv_sec, uint32_t tv_usec, uint32_t sequence) {
  std::vector<uint8_t> body;
  put_u32(&body, static_cast<uint32_t>(name.size() + 1));
  body.insert(body.end(), name.begin(), name.end());
  body.push_back(0);
  append_message(out, system_type, id, tv_sec, tv_usec, sequence, body.data(), body.size());
}

uint64_t DecoderCounters::rejected_total() const {
  uint64_t total = 0;
  for (uint64_t r : rejected) total += r;
  return total;
}

void StreamDecoder::reset() {
  cookie_done_ = false;
  broken_ = ParseError::None;
  partial_.clear();
  partial_header_ = MessageHeader{};
  events_.clear();
  senders_.clear();
  types_.clear();
}

void StreamDecoder::fail(ParseError e) {
  reject(e);
  broken_ = e;
  partial_.clear();
}

bool StreamDecoder::next(Event* out) {
  if (events_.empty()) return false;
  *out = std::move(events_.front());
  events_.pop_front();
  return true;
}

void StreamDecoder::feed(const uint8_t* data, size_t n) {
  counters_.bytes += n;
  while (n > 0 && !broken()) {
    if (!cookie_done_) {
      const size_t take = std::min(kCookieSize - partial_.size(), n);
      partial_.insert(partial_.end(), data, data + take);
      data += take;
      n -= take;
      if (partial_.size() < kCookieSize) return;
      Event ev;
      ev.kind = Event::Kind::Cookie;
      const ParseError e = check_cookie(partial_.data(), partial_.size(), &ev.name);
      partial_.clear();
      if (e != ParseError::None) {
        fail(e);
        return;
      }
      cookie_done_ = true;
      events_.push_back(std::move(ev));
      continue;
    }
    if (partial_.empty()) {
      // Whole messages straight from the caller's buffer.
      if (n < kHeaderSize) {
        partial_.assign(data, data + n);
        return;
      }
      MessageHeader h;
      const ParseError e = parse_header(data, n, &h);
      if (e != ParseError::None) {
        fail(e);
        return;
      }
      const size_t wire = h.wire_size();
      if (n >= wire) {
        handle(h, data + kHeaderSize);
        data += wire;
        n -= wire;
        continue;
      }
      partial_header_ = h;
      partial_.reserve(wire);  // bounded: wire <= 24 + kMaxPayload
      partial_.assign(data, data + n);
      return;
    }
    if (partial_.size() < kHeaderSize) {
      const size_t take = std::min(kHeaderSize - partial_.size(), n);
      partial_.insert(partial_.end(), data, data + take);
      data += take;
      n -= take;
      if (partial_.size() < kHeaderSize) return;
      const ParseError e = parse_header(partial_.data(), partial_.size(), &partial_header_);
      if (e != ParseError::None) {
        fail(e);
        return;
      }
      partial_.reserve(partial_header_.wire_size());
    }
    const size_t wire = partial_header_.wire_size();
    const size_t take = std::min(wire - partial_.size(), n);
    partial_.insert(partial_.end(), data, data + take);
    data += take;
    n -= take;
    if (partial_.size() < wire) return;
    handle(partial_header_, partial_.data() + kHeaderSize);
    partial_.clear();
  }
}

void StreamDecoder::handle(const MessageHeader& h, const uint8_t* payload) {
  ++counters_.messages;
  const size_t len = h.payload_size();
  if (h.type == kSenderDescription || h.type == kTypeDescription) {
    std::string name;
    const ParseError e = decode_description(payload, len, &name);
    if (e != ParseError::None) return reject(e);
    if (!in_range(h.sender)) return reject(ParseError::HugeCount);
    Event ev;
    ev.kind = h.type == kSenderDescription ? Event::Kind::SenderName : Event::Kind::TypeName;
    ev.id = h.sender;
    ev.name = name;
    (h.type == kSenderDescription ? senders_ : types_)[h.sender] = std::move(name);
    events_.push_back(std::move(ev));
    return;
  }
  if (h.type < 0) {
    if (h.type < kDisconnectMessage) return reject(ParseError::UnknownMessage);
    // UDP / log descriptions and the disconnect marker: nothing a TCP tracker client acts on.
    ++counters_.other;
    Event ev;
    ev.kind = Event::Kind::Other;
    ev.id = h.sender;
    ev.name = "system " + std::to_string(h.type);
    ev.msg_time_ns = h.time_ns();
    events_.push_back(std::move(ev));
    return;
  }
  const auto type = types_.find(h.type);
  if (type == types_.end()) return reject(ParseError::UnknownMessage);
  if (type->second != kPosQuatType) {
    ++counters_.other;
    Event ev;
    ev.kind = Event::Kind::Other;
    ev.id = h.sender;
    ev.name = type->second;
    ev.msg_time_ns = h.time_ns();
    events_.push_back(std::move(ev));
    return;
  }
  const auto sender = senders_.find(h.sender);
  if (sender == senders_.end()) return reject(ParseError::UnknownMessage);
  Event ev;
  ev.kind = Event::Kind::Pose;
  const ParseError e = decode_pos_quat(payload, len, &ev.pose);
  if (e != ParseError::None) return reject(e);
  ev.id = h.sender;
  ev.name = sender->second;
  ev.msg_time_ns = h.time_ns();
  ++counters_.poses;
  events_.push_back(std::move(ev));
}

}  // namespace pf::mocap_source::vrpn
