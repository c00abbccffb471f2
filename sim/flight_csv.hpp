#pragma once
// Per-step flight table (the columns the plot tool reads): t, true/measured/desired position,
// true/desired attitude, F_u, f_th, torque.
#include <cstdio>
#include <string>

#include "sim/closed_loop.hpp"

namespace pf::sim {

class FlightCsvWriter {
 public:
  explicit FlightCsvWriter(const std::string& path);  // throws std::runtime_error naming the path
  ~FlightCsvWriter();
  FlightCsvWriter(const FlightCsvWriter&) = delete;
  FlightCsvWriter& operator=(const FlightCsvWriter&) = delete;
  void write(const StepRecord& r);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

}  // namespace pf::sim
