#include "logger/csv_sink.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pf::logger {

CsvTopicSink::CsvTopicSink(const std::filesystem::path& path, const TopicCodec& codec)
    : path_(path), codec_(codec) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot open " + path_.string() + " for writing: " + std::strerror(errno));
  }
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
  std::string header;
  for (const auto& column : codec_.csv_columns()) {
    if (!header.empty()) header += ',';
    header += column;
  }
  header += '\n';
  put(header);
}

CsvTopicSink::~CsvTopicSink() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvTopicSink::write(const RecordedSample& sample) {
  row_.clear();
  codec_.append_csv_row(sample.message, row_);
  row_ += '\n';
  put(row_);
}

void CsvTopicSink::flush() {
  if (std::fflush(file_) != 0) {
    throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
  }
}

void CsvTopicSink::put(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
  }
}

SinkFactory csv_sink_factory(std::filesystem::path directory) {
  return [directory = std::move(directory)](const TopicCodec& codec) -> std::unique_ptr<TopicSink> {
    return std::make_unique<CsvTopicSink>(directory / csv_file_name(codec.topic()), codec);
  };
}

}  // namespace pf::logger
