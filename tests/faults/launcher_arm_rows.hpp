#pragma once
// The recorded pf/vehicle/control rows of a flight armed by the launcher and nobody else. The
// launcher repeats its ARM (same seq) until the controller flies, so a loaded machine records it
// more than once; any other request recorded (a rogue's KILL, another sender) is a failure.
#include <gtest/gtest.h>

#include "csv_table.hpp"
#include "passiflightPubSubTypes.h"

// `required`: the ARM itself must be among them. A recorder whose handshake with the arm tool
// outlasts the tool (DDS-Security across hosts, on a loaded machine) cannot have it: the topic is
// volatile, so no late reader is handed an old ARM.
inline void expect_only_the_launchers_arm(const pf::report::CsvTable& control, bool required = true) {
  if (required) {
    ASSERT_GE(control.rows(), 1u) << "the launcher's ARM was not recorded";
  }
  const auto action = control.column("action"), seq = control.column("seq"),
             sender = control.column("sender");
  for (std::size_t i = 0; i < control.rows(); ++i) {
    EXPECT_EQ(control.integer(i, action), pf::msg::CONTROL_ARM) << "row " << i;
    EXPECT_EQ(control.integer(i, seq), control.integer(0, seq)) << "row " << i;
    EXPECT_EQ(control.text(i, sender), "pf-launch") << "row " << i;
  }
}
