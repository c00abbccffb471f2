#include "sim/flight_csv.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pf::sim {

FlightCsvWriter::FlightCsvWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  std::fputs("t,px,py,pz,mx,my,mz,pdx,pdy,pdz,qw,qx,qy,qz,qdw,qdx,qdy,qdz,fux,fuy,fuz,fth,taux,tauy,tauz\n", file_);
}

FlightCsvWriter::~FlightCsvWriter() {
  if (file_) std::fclose(file_);
}

void FlightCsvWriter::write(const StepRecord& r) {
  const auto& p = r.truth.position;
  const auto& m = r.pose.position;
  const auto& d = r.reference.position;
  const auto& q = r.truth.orientation;
  const auto& qd = r.position.q_desired;
  const auto& f = r.position.force_world;
  const auto& tau = r.command.torque_body;
  std::fprintf(file_, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
               r.t, p.x(), p.y(), p.z(), m.x(), m.y(), m.z(), d.x(), d.y(), d.z(), q.w(), q.x(), q.y(), q.z(), qd.w(),
               qd.x(), qd.y(), qd.z(), f.x(), f.y(), f.z(), r.command.thrust, tau.x(), tau.y(), tau.z());
}

}  // namespace pf::sim
