#include "link_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pf::linkem {

namespace {
double number(const std::string& word, const char* what, double max) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || !std::isfinite(v) || v < 0.0 || v > max) {
    std::ostringstream s;
    s << what << " '" << word << "': expected a number from 0 to " << max;
    throw std::invalid_argument(s.str());
  }
  return v;
}
}  // namespace

Impairment parse_impairment(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.size() > 3)
    throw std::invalid_argument("'" + text + "': expected DELAY_MS [JITTER_MS [LOSS_PCT]]");
  Impairment i;
  if (words.size() > 0) i.delay_ms = number(words[0], "delay", 10'000.0);
  if (words.size() > 1) i.jitter_ms = number(words[1], "jitter", 10'000.0);
  if (words.size() > 2) i.loss_pct = number(words[2], "loss", 100.0);
  return i;
}

std::string describe(const Impairment& i) {
  std::ostringstream s;
  s << "delay " << i.delay_ms << " ms, jitter " << i.jitter_ms << " ms, loss " << i.loss_pct << " %";
  return s.str();
}

DelayLine::DelayLine(Impairment impairment, uint64_t seed) : impairment_(impairment), random_(seed) {}

bool DelayLine::push(std::vector<uint8_t> frame, int64_t now_ns) {
  ++counts_.arrived;
  // Drawn for every frame whatever the settings, so a seed gives the same losses after a change.
  const double loss_draw = std::uniform_real_distribution<double>(0.0, 100.0)(random_);
  const double spread = std::normal_distribution<double>(0.0, 1.0)(random_);
  if (loss_draw < impairment_.loss_pct) {
    ++counts_.lost;
    return false;
  }
  if (queue_.size() >= impairment_.limit) {
    ++counts_.overflowed;
    return false;
  }
  const double delay_ns = std::max(0.0, (impairment_.delay_ms + impairment_.jitter_ms * spread) * 1e6);
  const int64_t due = std::max(now_ns + static_cast<int64_t>(delay_ns), last_due_ns_);
  last_due_ns_ = due;
  queue_.push_back({due, std::move(frame)});
  return true;
}

std::optional<int64_t> DelayLine::next_due_ns() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().due_ns;
}

std::optional<std::vector<uint8_t>> DelayLine::pop_due(int64_t now_ns) {
  if (queue_.empty() || queue_.front().due_ns > now_ns) return std::nullopt;
  auto frame = std::move(queue_.front().frame);
  queue_.pop_front();
  ++counts_.delivered;
  return frame;
}

}  // namespace pf::linkem
