// The checks every reader makes before a sample reaches anything (one mechanism for every
// transport: dds::Reader and the loopback call the gate): fields finite and inside the physical
// envelope of their type (scenario key failsafe.envelope), the stamp's time that of its step,
// seq strictly increasing and never further ahead than the time since the previous sample
// allows, and one writer per topic and instance: the reader locks onto the first writer it
// accepts and refuses every other until that one is gone (where the topic's writer runs a
// standby, StepGate also chooses whose samples are used). A refused sample is counted per reason
// (InputStatus.refused) and logged at most once a second per input with the reason and field.
#pragma once

#include "shipland/dds/field_checks.hpp"
#include "shipland/dds/standby_rule.hpp"
#include "shipland/dds/step_gate.hpp"
