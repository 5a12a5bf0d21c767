// The chip's parameters (ehs/embedded/param_layout.hpp): what export-c writes is what the chip
// reads back, for every law, every kind of slot, and values that are not the defaults (so that a
// reader that read nothing would not pass).
#include "ehs/embedded/param_layout.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/control/controller_type.hpp"

namespace ehs::mcu {
namespace {

/// Every slot's values, with its kind; changes each number and flips each flag and choice.
struct Mutator {
  void number(const SlotInfo&, double& x) { x = x == 0.0 ? 0.25 : (std::isinf(x) ? 10.0 : x * 1.5); }
  void flag(const SlotInfo&, bool& x) { x = !x; }
  template <class E>
  void choice(const SlotInfo&, E& x, NameList names) {
    EXPECT_TRUE(choice_from_code(std::fmod(choice_code(x) + 1.0, static_cast<double>(names.size())), names.size(), x));
  }
  void optional_number(const SlotInfo&, std::optional<double>& x) { x = 1234.5; }
  template <class E>
  void optional_choice(const SlotInfo&, std::optional<E>& x, NameList names) {
    E e{};
    EXPECT_TRUE(choice_from_code(static_cast<double>(names.size() - 1), names.size(), e));
    x = e;
  }
};

/// For each choice slot: the code's name in the slot's list is the value's own name.
struct NameCheck {
  template <class E>
  void choice(const SlotInfo& s, E& x, NameList names) {
    const double code = choice_code(x);
    ASSERT_LT(code, static_cast<double>(names.size())) << s.key;
    EXPECT_EQ(names[static_cast<std::size_t>(code)], to_string(x)) << s.section << "." << s.key;
  }
  void number(const SlotInfo&, double&) {}
  void flag(const SlotInfo&, bool&) {}
  void optional_number(const SlotInfo&, std::optional<double>&) {}
  template <class E>
  void optional_choice(const SlotInfo& s, std::optional<E>& x, NameList names) {
    if (x) {
      E e = *x;
      choice(s, e, names);
    }
  }
};

template <class Entry>
void round_trip() {
  SCOPED_TRACE(std::string(Entry::kName));
  ControllerInputs<Entry> in;
  Mutator m;
  for_each_slot<Entry>(in, m);
  const auto layout = layout_summary<Entry>();
  std::vector<double> values(layout.count, std::numeric_limits<double>::quiet_NaN());
  ASSERT_EQ(write_slots<Entry>(in, values.data(), values.size()), layout.count);
  ControllerInputs<Entry> back;  // the defaults, which every slot of `in` differs from
  ASSERT_EQ(read_slots<Entry>(values.data(), values.size(), back), layout.count);
  std::vector<double> again(layout.count);
  write_slots<Entry>(back, again.data(), again.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    // NaN only where an optional is unset; here every one is set.
    EXPECT_EQ(std::memcmp(&values[i], &again[i], sizeof(double)), 0) << "slot " << i << ": " << values[i] << " "
                                                                        << again[i];
  }
  // And the defaults read back differ from the mutated values: the test sees a reader that
  // reads nothing.
  ControllerInputs<Entry> defaults;
  std::vector<double> plain(layout.count);
  write_slots<Entry>(defaults, plain.data(), plain.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < values.size(); ++i) differ += std::memcmp(&values[i], &plain[i], sizeof(double)) != 0;
  EXPECT_EQ(differ, layout.count);
  NameCheck names;
  for_each_slot<Entry>(back, names);
}

TEST(ParamLayout, EveryLawsSlotsReadBackWhatWasWritten) {
  [&]<class... Es>(TypeList<Es...>) { (round_trip<Es>(), ...); }(ControllerRegistry{});
}

TEST(ParamLayout, BadCodesAndShortBuffersAreNamed) {
  using Entry = RobustNnBackstepping;
  ControllerInputs<Entry> in;
  const auto layout = layout_summary<Entry>();
  std::vector<double> values(layout.count);
  write_slots<Entry>(in, values.data(), values.size());
  // controller.nn_enabled is the first flag, right after simulation.sample_time_s.
  values[1] = 0.5;
  ControllerInputs<Entry> out;
  EXPECT_EQ(read_slots<Entry>(values.data(), values.size(), out), 1U);
  values[1] = 1.0;
  EXPECT_EQ(read_slots<Entry>(values.data(), values.size(), out), layout.count);
  EXPECT_NE(read_slots<Entry>(values.data(), values.size() - 1, out), values.size() - 1);
  EXPECT_NE(read_slots<Entry>(values.data(), values.size() - 1, out), layout.count);
}

TEST(ParamLayout, TheFingerprintTellsLawsApart) {
  std::set<std::uint32_t> seen;
  [&]<class... Es>(TypeList<Es...>) { (seen.insert(layout_summary<Es>().hash), ...); }(ControllerRegistry{});
  EXPECT_EQ(seen.size(), ControllerRegistry::size);
  static_assert(layout_summary<RobustNnBackstepping>().count > 40);  // computed at compile time
}

}  // namespace
}  // namespace ehs::mcu
