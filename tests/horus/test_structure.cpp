// The models' interface as the application sees it: states, params, modes,
// tables, outputs, events (names, directions, actions) and the G-stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

using Dir = events::Direction;
using Kind = ActionInfo::Kind;

void expect_interface(const Evaluator& ev, bool with_wind) {
  const KernelInfo& in = ev.info();
  EXPECT_EQ(in.state_names, (std::vector<std::string>{"r", "tau", "delta", "V", "gamma", "chi", "Q"}));
  std::vector<std::string> tables = {"alpha_profile", "sigma_profile"};
  if (with_wind) tables.insert(tables.end(), {"wind_north", "wind_east", "wind_down"});
  EXPECT_EQ(in.table_names, tables);
  EXPECT_EQ(in.mode_names, std::vector<std::string>{"bank_flip"});
  EXPECT_EQ(in.default_modes, std::vector<double>{1.0});
  const std::set<std::string> outputs(in.output_names.begin(), in.output_names.end());
  for (const char* o :
       {"H",     "Mach",  "alpha",  "sigma",     "q_c",    "n_g",    "q_bar",  "d",       "E",      "d_dot",
        "chi_e", "chi_T", "chi_db", "bank_sign", "rho",    "T_atm",  "P_atm",  "a_sound", "M_mol",  "V_A",
        "C_D",   "C_L",   "f_D",    "f_L",       "f_D_TG", "f_S_TG", "f_L_TG", "g_down",  "g_north"})
    EXPECT_TRUE(outputs.count(o)) << o;
  if (with_wind) {
    for (const char* o : {"alpha_A", "beta_A", "sigma_A", "gamma_A", "chi_A"}) EXPECT_TRUE(outputs.count(o)) << o;
  }

  struct Want {
    const char* name;
    Dir dir;
    Kind kind;
  };
  const Want want[] = {{"reversal_minus", Dir::up, Kind::AssignMode},
                       {"reversal_plus", Dir::up, Kind::AssignMode},
                       {"taem", Dir::down, Kind::Stop},
                       {"miss", Dir::up, Kind::Stop},
                       {"low_mach", Dir::down, Kind::Stop},
                       {"skip_out", Dir::up, Kind::Stop},
                       {"ground", Dir::down, Kind::Stop},
                       {"heat_flux_limit", Dir::any, Kind::Record},
                       {"load_limit", Dir::any, Kind::Record},
                       {"dynamic_pressure_limit", Dir::any, Kind::Record}};
  ASSERT_EQ(in.events.size(), std::size(want));
  for (const Want& w : want) {
    const EventInfo& e = ev.event_info(w.name);
    EXPECT_EQ(e.direction, w.dir) << w.name;
    ASSERT_EQ(e.actions.size(), 1u) << w.name;
    EXPECT_EQ(e.actions[0].kind, w.kind) << w.name;
    EXPECT_FALSE(e.has_finder) << w.name;
  }
  // Piecewise: 3 atmosphere (on H), Mach 20, dead band (on d).
  ASSERT_EQ(in.n_piecewise, 5);
  EXPECT_EQ(ev.piecewise_on("H").size(), 3u);
  EXPECT_EQ(ev.piecewise_on("Mach").size(), 1u);
  ASSERT_EQ(ev.piecewise_on("d").size(), 1u);
  const auto& db = in.piecewise[static_cast<std::size_t>(ev.piecewise_on("d")[0])].breakpoints;
  ASSERT_EQ(db.size(), 2u);
  EXPECT_NEAR(db[0], 10 * kDeg, 1e-15);
  EXPECT_NEAR(db[1], 30 * kDeg, 1e-15);
}

TEST(Structure, NoWind) { expect_interface(Evaluator("horus.ode"), false); }
TEST(Structure, Wind) { expect_interface(Evaluator("horus_wind.ode"), true); }

TEST(Structure, ParamsShared) {
  const Evaluator a("horus.ode"), b("horus_wind.ode");
  ASSERT_EQ(a.info().params.size(), b.info().params.size());
  EXPECT_EQ(a.info().default_params, b.info().default_params);
  for (const char* p : {"mass", "S_ref", "R_N", "bank_sign0", "delta_T", "tau_T", "H0", "tau0", "delta0", "V0",
                        "gamma0", "chi0", "E_nodes", "alpha_nodes", "sigma_nodes"})
    EXPECT_NO_THROW(a.param_array(p)) << p;
}

}  // namespace
}  // namespace taylorc::horus_test
