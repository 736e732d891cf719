#pragma once
// Where a bed's populations sit against how they respond (issue 46): the difference of two
// populations' mean temperatures split exactly, frame by frame, over a grid's cells, into the part
// that comes of their sitting in different cells and the part that comes of their heating
// differently in the same cell. Over the beads of the cells counted (at least min_beads beads):
//
//   Tbar_P - Tbar = sum_c (w_P,c - w_c) Tbar_c  +  sum_c w_P,c (Tbar_P,c - Tbar_c)
//                   \_ position of P _______/     \_ response of P ____________/
//
// with w_P,c = n_P,c / N_P the share of population P's counted beads in cell c, w_c = n_c / N the
// cell's share of all counted beads, Tbar_c the cell's mean temperature and Tbar_P,c P's mean in
// it (a cell without P beads adds nothing to P's response). For two populations A, B the
// differences give the form,
//
//   Tbar_A - Tbar_B = sum_c (w_A,c - w_B,c) Tbar_c + sum_c [w_A,c (Tbar_A,c - Tbar_c) - w_B,c (Tbar_B,c - Tbar_c)],
//
// the position term zero when both are spread over the cells alike, the response term zero when
// in every cell both have the cell's mean. The populations' variance between them (design.md's
// variance split, over the counted beads), sigma^2_between = sum_P W_P (Tbar_P - Tbar)^2 with
// W_P = N_P / N, splits the same way into sum_P W_P position_P^2 + sum_P W_P response_P^2 and the
// cross term 2 sum_P W_P position_P response_P. Every term is computed on temperatures less the
// counted beads' mean (which changes none of them), so that the sums keep their digits.
#include <cstddef>
#include <vector>

namespace tumble {

struct PositionResponse {
  std::size_t cells_used = 0, beads_counted = 0;
  double t_mean_k = 0; // of the counted beads
  struct Population {
    std::size_t counted = 0;                     // N_P
    double t_mean_k = 0;                          // Tbar_P over its counted beads
    double deviation_k = 0;                       // Tbar_P - Tbar, to all its digits
    double position_k = 0, response_k = 0;        // the two parts of deviation_k
  };
  std::vector<Population> populations;
  double var_between_k2 = 0, var_position_k2 = 0, var_response_k2 = 0, var_cross_k2 = 0;
};

// `cell`: each bead's cell (-1: in none) among `cells`; `members[P][i]`: bead i belongs to P.
PositionResponse position_response(const std::vector<int>& cell, std::size_t cells, const std::vector<std::vector<char>>& members,
                                   const std::vector<float>& temperature, std::size_t min_beads);

} // namespace tumble
