// --heat-variant all's tables (analysis/pipeline/heat_variant_tables.h): the run's own table whole,
// then each variant's thermal columns, named COLUMN@NAME; the mechanical columns once.
#include <catch2/catch.hpp>

#include "common/error.h"
#include "pipeline/heat_variant_tables.h"

using namespace tumble;

TEST_CASE("the mechanical columns are told from the thermal ones", "[unit][analysis][variants]") {
  for (const char* c : {"log", "frame", "time_s", "beads", "cells_used", "count_CA-3", "fraction_small", "msi_PP-3", "msi_floor_x",
                        "t_w_mean_s_small", "n_w_sd_small", "r_from_m", "beads_per_frame", "cell", "a1"})
    CHECK(mechanical_column(c));
  for (const char* c : {"t_mean_c", "tsi_k", "var_within_k2", "var_between_k2", "t_mean_CA-3_c", "tsi_CA-3_k", "direct_wall_share",
                        "q_w_mean_j_small", "heat_content_j_small", "wall_share_small", "pearson_r_small", "slope_k_per_s_small"})
    CHECK_FALSE(mechanical_column(c));
}

TEST_CASE("tables of several heat channels merge into one, thermal columns per variant", "[unit][analysis][variants]") {
  const std::string own = "# tumble-analyze\n# log a.h5\nlog,frame,msi_x,tsi_k,\"t_mean_a,b_c\"\n\"a,1.h5\",0,0.5,1.25,30\na.h5,1,0.4,1.5,31\n";
  const std::string edem = "# tumble-analyze\n# log a.h5\nlog,frame,msi_x,tsi_k,\"t_mean_a,b_c\"\n\"a,1.h5\",0,0.5,0.75,28\na.h5,1,0.4,0.9,29\n";
  const std::string merged = merge_heat_channel_tables({own, edem}, {"", "edem"});
  CHECK(merged == "# tumble-analyze\n# log a.h5\n# heat variants: COLUMN@NAME is variant NAME's (the same trajectory, its own thermal "
                  "model); the others are the run's own\nlog,frame,msi_x,tsi_k,\"t_mean_a,b_c\",tsi_k@edem,\"t_mean_a,b_c@edem\"\n"
                  "\"a,1.h5\",0,0.5,1.25,30,0.75,28\na.h5,1,0.4,1.5,31,0.9,29\n");
  // Tables that do not line up (another frame count) are refused, not glued.
  CHECK_THROWS_AS(merge_heat_channel_tables({own, "log,frame,msi_x,tsi_k\na.h5,0,0.5,1\n"}, {"", "edem"}), InputError);
}
