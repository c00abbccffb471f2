#include "synthetic_flight.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pf::plot::test {
namespace {

constexpr double kMass_kg = 0.4306;
constexpr double kGravity_mps2 = 9.81;
constexpr double kLagTimeConstant_s = 0.8;

std::array<double, 3> set_point_at(double t) {
  if (t < 5.0) return {0.0, 0.0, 1.0};
  if (t < 10.0) return {1.0, 0.0, 1.0};
  if (t < 15.0) return {1.0, 1.0, 1.0};
  if (t < 20.0) return {0.0, 1.0, 1.0};
  return {0.0, 0.0, 1.0};
}

// Quaternion (w, x, y, z) of a rotation vector, for smooth made-up attitudes.
std::array<double, 4> quaternion_of(double rx, double ry, double rz) {
  const double angle = std::sqrt(rx * rx + ry * ry + rz * rz);
  if (angle == 0.0) return {1.0, 0.0, 0.0, 0.0};
  const double s = std::sin(angle / 2.0) / angle;
  return {std::cos(angle / 2.0), s * rx, s * ry, s * rz};
}

}  // namespace

ScratchDir::ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name()
                                : std::string("no_test");
  path_ = std::filesystem::temp_directory_path() /
          ("pf_plot_tests_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<std::string> standard_columns() {
  return {"t",   "px",  "py",  "pz",  "mx",  "my",  "mz",  "pdx",  "pdy",  "pdz",  "qw",  "qx", "qy",
          "qz",  "qdw", "qdx", "qdy", "qdz", "fux", "fuy", "fuz",  "fth",  "taux", "tauy", "tauz"};
}

void write_synthetic_flight(const std::filesystem::path& csv, const SyntheticFlight& flight) {
  const std::vector<std::string> columns =
      flight.columns.empty() ? standard_columns() : flight.columns;
  std::ofstream out(csv);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';

  const double dt = flight.duration_s / static_cast<double>(flight.rows - 1);
  std::array<double, 3> p = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < flight.rows; ++i) {
    const double t = static_cast<double>(i) * dt;
    const auto pd = set_point_at(t);
    std::map<std::string, double> v;
    v["t"] = t;
    const std::array<std::string, 3> axis = {"x", "y", "z"};
    std::array<double, 3> force{};
    for (std::size_t k = 0; k < 3; ++k) {
      const double noise = flight.measurement_noise ? 0.03 * std::sin(37.0 * t + 2.0 * k) : 0.0;
      v["p" + axis[k]] = p[k];
      v["m" + axis[k]] = p[k] + noise;
      v["pd" + axis[k]] = pd[k];
      force[k] = 5.0 * (pd[k] - p[k]) + (k == 2 ? kMass_kg * kGravity_mps2 : 0.0);
      v["fu" + axis[k]] = force[k];
      v["tau" + axis[k]] = 0.01 * std::sin(0.7 * t + static_cast<double>(k));
    }
    v["fth"] = std::sqrt(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]);
    const auto q = quaternion_of(0.2 * std::sin(t), 0.1 * std::cos(0.5 * t), 0.05 * t / 25.0);
    const auto qd = quaternion_of(0.2 * std::sin(t + 0.1), 0.1 * std::cos(0.5 * t + 0.05),
                                  0.05 * t / 25.0);
    const std::array<std::string, 4> parts = {"w", "x", "y", "z"};
    for (std::size_t k = 0; k < 4; ++k) {
      v["q" + parts[k]] = q[k];
      v["qd" + parts[k]] = qd[k];
    }

    std::ostringstream line;
    line.precision(10);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) line << ',';
      const auto found = v.find(columns[c]);
      if (found == v.end()) {
        line << "cruise";
      } else {
        line << found->second;
      }
    }
    out << line.str() << '\n';

    for (std::size_t k = 0; k < 3; ++k) p[k] += (pd[k] - p[k]) * dt / kLagTimeConstant_s;
  }
  if (!out) throw std::runtime_error("cannot write synthetic flight " + csv.string());
}

std::vector<std::vector<double>> read_data_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    std::string field;
    while (fields >> field) row.push_back(field == "NaN" ? std::nan("") : std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

bool starts_with_png_signature(const std::filesystem::path& file) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(file, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() != static_cast<std::streamsize>(sizeof head)) return false;
  return std::equal(std::begin(head), std::end(head), std::begin(kSignature));
}

}  // namespace pf::plot::test
