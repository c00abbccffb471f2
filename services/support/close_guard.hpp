#pragma once
#include "dds/participant.hpp"

namespace pf::service {

// Declared after the objects that DDS callbacks capture, so it is destroyed before them: the
// participant stops every callback first, on normal return and on an exception alike.
class CloseParticipantFirst {
 public:
  explicit CloseParticipantFirst(dds::Participant& participant) : participant_(participant) {}
  ~CloseParticipantFirst() { participant_.close(); }
  CloseParticipantFirst(const CloseParticipantFirst&) = delete;
  CloseParticipantFirst& operator=(const CloseParticipantFirst&) = delete;

 private:
  dds::Participant& participant_;
};

}  // namespace pf::service
