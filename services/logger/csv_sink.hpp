#pragma once
// One CSV file per topic (format in csv_format.hpp), named csv_file_name(topic) in a directory.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "logger/topic_sink.hpp"

namespace pf::logger {

class CsvTopicSink final : public TopicSink {
 public:
  // Creates (truncates) the file and writes the header. Throws std::runtime_error naming the
  // file when it cannot be opened or written.
  CsvTopicSink(const std::filesystem::path& path, const TopicCodec& codec);
  ~CsvTopicSink() override;
  CsvTopicSink(const CsvTopicSink&) = delete;
  CsvTopicSink& operator=(const CsvTopicSink&) = delete;

  void write(const RecordedSample& sample) override;
  void flush() override;

 private:
  void put(const std::string& text);

  std::filesystem::path path_;
  const TopicCodec& codec_;
  // stdio's own 4 KiB meant a write(2) every ten rows, thousands a second at the lockstep rate;
  // the recorder flushes every second and before it acknowledges, so a larger one loses nothing.
  static constexpr std::size_t kBufferBytes = 64 * 1024;
  std::unique_ptr<char[]> buffer_;
  std::FILE* file_ = nullptr;
  std::string row_;  // reused so a row costs no allocation in steady state
};

SinkFactory csv_sink_factory(std::filesystem::path directory);

}  // namespace pf::logger
