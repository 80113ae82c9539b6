// The field table (dds/fields.hpp) against the IDL it states: every member of every per-step
// type, in order, arrays element by element; validation, the recording's columns and inject's
// --set all read it, so a member missing here would be unchecked, unrecorded and unsettable.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "shipland/dds/field_checks.hpp"
#include "shipland/dds/fields.hpp"
#include "shipland/recording/codecs.hpp"

namespace shipland {
namespace {

// The members of each struct of the IDL, stamp left out, arrays as name_0 .. name_{n-1}.
std::map<std::string, std::vector<std::string>> IdlMembers() {
  std::ifstream in(std::string(SHIPLAND_SOURCE_DIR) + "/idl/ShiplandTypes.idl");
  EXPECT_TRUE(in) << "idl/ShiplandTypes.idl";
  std::stringstream text;
  text << in.rdbuf();
  std::map<std::string, std::vector<std::string>> out;
  const std::regex struct_re(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member_re(R"(^\s*[\w ]+?\s+(\w+)\s*(?:\[(\d+)\])?\s*;)");
  const std::string all = text.str();
  for (std::sregex_iterator s(all.begin(), all.end(), struct_re), end; s != end; ++s) {
    std::vector<std::string>& names = out[(*s)[1]];
    std::istringstream body((*s)[2].str());
    for (std::string line; std::getline(body, line);) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (!std::regex_search(line, m, member_re) || m[1] == "stamp") continue;
      if (m[2].matched) {
        for (int i = 0; i < std::stoi(m[2]); ++i)
          names.push_back(m[1].str() + "_" + std::to_string(i));
      } else {
        names.push_back(m[1]);
      }
    }
  }
  return out;
}

template <typename T>
std::vector<std::string> TableNames() {
  std::vector<std::string> names;
  for (const auto& f : dds::FieldsOf<T>()) {
    if (f.name != "instance") names.push_back(f.name);
  }
  return names;
}

TEST(Fields, TheTableListsEveryMemberOfTheIdlInItsOrder) {
  const auto idl = IdlMembers();
  ASSERT_EQ(idl.count("VesselState"), 1u);
  EXPECT_EQ(TableNames<msg::VesselState>(), idl.at("VesselState"));
  EXPECT_EQ(TableNames<msg::VesselTruth>(), idl.at("VesselTruth"));
  EXPECT_EQ(TableNames<msg::QuadrotorState>(), idl.at("QuadrotorState"));
  EXPECT_EQ(TableNames<msg::QuadrotorTruth>(), idl.at("QuadrotorTruth"));
  EXPECT_EQ(TableNames<msg::DisturbanceEstimate>(), idl.at("DisturbanceEstimate"));
  EXPECT_EQ(TableNames<msg::ControlCommand>(), idl.at("ControlCommand"));
  EXPECT_EQ(TableNames<msg::LandingStatus>(), idl.at("LandingStatus"));
  // The parse itself: a type with arrays and scalars.
  EXPECT_EQ(idl.at("QuadrotorTruth"),
            (std::vector<std::string>{"d_f_N_0", "d_f_N_1", "d_f_N_2", "d_m_Nm_0", "d_m_Nm_1",
                                      "d_m_Nm_2"}));
}

// Each field reads back what was written, through its own member (no two share one).
template <typename T>
void ExpectEachFieldItsOwnMember() {
  const auto& fields = dds::FieldsOf<T>();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    T m;
    fields[i].set(m, 1.0);
    for (std::size_t j = 0; j < fields.size(); ++j) {
      EXPECT_EQ(fields[j].get(m), i == j ? 1.0 : 0.0)
          << fields[i].name << " set, " << fields[j].name;
    }
  }
}

TEST(Fields, EachFieldReadsAndWritesItsOwnMember) {
  ExpectEachFieldItsOwnMember<msg::VesselState>();
  ExpectEachFieldItsOwnMember<msg::VesselTruth>();
  ExpectEachFieldItsOwnMember<msg::QuadrotorState>();
  ExpectEachFieldItsOwnMember<msg::QuadrotorTruth>();
  ExpectEachFieldItsOwnMember<msg::DisturbanceEstimate>();
  ExpectEachFieldItsOwnMember<msg::ControlCommand>();
  ExpectEachFieldItsOwnMember<msg::LandingStatus>();
}

TEST(Fields, IntegersAndFlagsAreClampedFromAnyNumber) {
  msg::QuadrotorState m;
  const auto* seq = dds::FindField<msg::QuadrotorState>("command_seq");
  const auto* hold = dds::FindField<msg::QuadrotorState>("autopilot_hold");
  ASSERT_NE(seq, nullptr);
  ASSERT_NE(hold, nullptr);
  EXPECT_FALSE(seq->real);
  seq->set(m, std::nan(""));
  EXPECT_EQ(m.command_seq(), 0u);
  seq->set(m, 1e300);
  EXPECT_EQ(m.command_seq(), std::numeric_limits<std::uint64_t>::max());
  seq->set(m, -5);
  EXPECT_EQ(m.command_seq(), 0u);
  hold->set(m, 2.0);
  EXPECT_TRUE(m.autopilot_hold());
  hold->set(m, std::nan(""));
  EXPECT_FALSE(m.autopilot_hold());
  EXPECT_EQ(dds::FindField<msg::QuadrotorState>("no_such_field"), nullptr);
}

// A recording's columns: the table less the truth a state carries (that is its truth table).
TEST(Fields, TheRecordingsColumnsAreTheTableLessTheTruthAStateCarries) {
  std::vector<std::string> columns;
  for (const auto& f : recording::VesselStateCodec().fields) columns.push_back(f.name);
  ASSERT_FALSE(columns.empty());
  EXPECT_EQ(columns.front(), "x2_m");
  EXPECT_EQ(columns.back(), "instance");
  for (const auto& c : columns) EXPECT_EQ(c.rfind("truth_", 0), std::string::npos) << c;
  EXPECT_EQ(recording::QuadrotorTruthCodec().fields.size(), 7u);  // six and the instance
}

// Every field a reader checks refuses NaN naming the field's label, and one it does not check
// lets NaN through (its checks are elsewhere, or it has no physical meaning).
template <typename T>
void ExpectNanRefusedWhereChecked(const dds::ValidationLimits& l) {
  for (const auto& f : dds::FieldsOf<T>()) {
    if (!f.real) continue;
    T m;
    m.stamp().sim_time_s(0.0);
    f.set(m, std::nan(""));
    const auto p = dds::CheckFields(m, l);
    if (f.rule.kind == dds::FieldRule::Kind::kNone) {
      EXPECT_FALSE(p.has_value()) << f.name;
    } else {
      ASSERT_TRUE(p.has_value()) << f.name;
      EXPECT_EQ(p->field, f.label + " = nan") << f.name;
      EXPECT_EQ(p->reason, dds::Refusal::kNotFinite);
    }
  }
}

TEST(Fields, EveryCheckedFieldRefusesNanByItsLabel) {
  dds::ValidationLimits l;
  l.bounds.lower = core::Vec4(0.0, -10.0, -10.0, -10.0);
  l.bounds.upper = core::Vec4(40.0, 10.0, 10.0, 10.0);
  l.steps = 1000;
  ExpectNanRefusedWhereChecked<msg::VesselState>(l);
  ExpectNanRefusedWhereChecked<msg::VesselTruth>(l);
  ExpectNanRefusedWhereChecked<msg::QuadrotorState>(l);
  ExpectNanRefusedWhereChecked<msg::QuadrotorTruth>(l);
  ExpectNanRefusedWhereChecked<msg::DisturbanceEstimate>(l);
  ExpectNanRefusedWhereChecked<msg::ControlCommand>(l);
  ExpectNanRefusedWhereChecked<msg::LandingStatus>(l);
  // The envelope's own figure, with the limit spelled out.
  msg::QuadrotorState q;
  q.p_E_m()[2] = 2.0e3;
  const auto p = dds::CheckFields(q, l);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->field, "p_E_m[2] = 2000 (|p_E_m[2]| <= 1000)");
}

}  // namespace
}  // namespace shipland
