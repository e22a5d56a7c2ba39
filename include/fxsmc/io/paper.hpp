/// @file
/// The paper's published numbers (Table 2, Section 5 bullets), used ONLY in columns labelled
/// as the paper's. Nothing computed by fxsmc is ever taken from here.
#pragma once

#include <array>
#include <string_view>

namespace fxsmc::paper {

struct Table2Column {
  std::string_view method;
  double ISV_u_printed;  ///< the number printed in the row "ISV_u x 10^6" (scaling ambiguous)
  double IAE_e1, IAE_e2, IAE_ehat1, IAE_ehat2, IAE_xtilde1, IAE_xtilde2, IAE_Z;
};

/// Table 2 of the paper, as printed.
inline constexpr std::array<Table2Column, 3> kTable2 = {{
    {"ffsmc", 3.1075, 0.5550, 3.8595, 0.3837, 3.5932, 0.1296, 0.3750, 0.5956},
    {"ftsmc", 3.1782, 0.5628, 3.8667, 0.4746, 3.5965, 0.2568, 0.3758, 0.9282},
    {"ofsmc", 1.8411e5, 0.5256, 3.9949, 3.4218, 3.8411, 3.8621, 0.3754, 4.9613},
}};

/// Table 2's rows in the paper's order (metrics/metric_table.hpp MetricDef::table2_row indexes
/// this): the key under table2.json "paper_as_printed" and the printed number.
struct Table2Row {
  std::string_view key;
  double Table2Column::*value;
};
inline constexpr std::array<Table2Row, 8> kTable2Rows = {{
    {"ISV_u_printed_row_x1e6", &Table2Column::ISV_u_printed},
    {"IAE_e1", &Table2Column::IAE_e1},
    {"IAE_e2", &Table2Column::IAE_e2},
    {"IAE_ehat1", &Table2Column::IAE_ehat1},
    {"IAE_ehat2", &Table2Column::IAE_ehat2},
    {"IAE_xtilde1", &Table2Column::IAE_xtilde1},
    {"IAE_xtilde2", &Table2Column::IAE_xtilde2},
    {"IAE_Z", &Table2Column::IAE_Z},
}};

/// Section 5 bullets: approximate convergence times (s) read off the paper's figures.
struct ConvergenceColumn {
  std::string_view method;
  double xhat1_to_x1, xhat2_to_x2, e1, e2, dhat_to_d;
};
inline constexpr std::array<ConvergenceColumn, 3> kConvergence = {{
    {"ffsmc", 0.1, 0.3, 0.5, 0.4, 0.8},
    {"ftsmc", 0.2, 0.3, 0.5, 0.4, 0.9},
    {"ofsmc", 0.4, 0.35, 0.8, 0.6, 0.9},
}};

/// The bullets in order (MetricDef::section5_bullet indexes this).
inline constexpr std::array<double ConvergenceColumn::*, 5> kConvergenceBullets = {
    &ConvergenceColumn::xhat1_to_x1, &ConvergenceColumn::xhat2_to_x2, &ConvergenceColumn::e1,
    &ConvergenceColumn::e2, &ConvergenceColumn::dhat_to_d};

}  // namespace fxsmc::paper
