// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_MULTILABEL_ENERGY_H
#define CGAL_POLYCUBE_MULTILABEL_ENERGY_H

#include <CGAL/assertions.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * A multi-label energy over `N` nodes and `L` labels:
 * \f$ E(l) = \sum_p D_p(l_p) + \sum_{(p,q)} w_{pq}\, V_{t(pq)}(l_p, l_q) \f$.
 *
 * Unary costs \f$ D_p(l) \f$ default to `0` and may be `+infinity` (label `l` is forbidden for `p`).
 * Each pairwise term links an ordered node pair `(p, q)` to a non-negative weight \f$ w_{pq} \f$ and to a
 * shared `L x L` table \f$ V_t \f$ (row: label of `p`, column: label of `q`), whose entries may be `+infinity`
 * (label pair forbidden). A forbidden entry stays forbidden whatever the weight, also when the weight is `0`.
 * The tables are not restricted to the Potts model.
 *
 * The class only stores the energy; `Alpha_expansion` minimizes it. The pair structure is meant to be built
 * once; the unary costs and the pair weights may be changed afterwards.
 */
class Multilabel_energy
{
public:
  /// \name Creation
  /// @{

  /// creates an energy over `number_of_nodes` nodes and `number_of_labels` labels, with all unary costs `0` and no pair.
  /// \pre `number_of_labels >= 1` and both counts fit in 32 bits.
  Multilabel_energy(std::size_t number_of_nodes, std::size_t number_of_labels)
    : n_(number_of_nodes), l_(number_of_labels), unary_(number_of_nodes * number_of_labels, 0.)
  {
    CGAL_precondition(number_of_labels >= 1);
    CGAL_precondition(number_of_nodes < (std::size_t(1) << 32) && number_of_labels < (std::size_t(1) << 16));
  }
  /// @}

  /// \name Sizes
  /// @{

  /// returns the number of nodes `N`.
  std::size_t number_of_nodes() const { return n_; }
  /// returns the number of labels `L`.
  std::size_t number_of_labels() const { return l_; }
  /// returns the number of pairwise terms.
  std::size_t number_of_pairs() const { return pair_p_.size(); }
  /// returns the number of label-pair tables.
  std::size_t number_of_pair_tables() const { return table_max_abs_.size(); }
  /// @}

  /// \name Unary terms
  /// @{

  /// sets \f$ D_p(l) \f$ to `cost`. `+infinity` forbids label `l` for node `p`.
  /// \pre `p < number_of_nodes()`, `l < number_of_labels()`, `cost` is not NaN and not `-infinity`.
  void set_unary(std::size_t p, std::size_t l, double cost)
  {
    CGAL_precondition(p < n_ && l < l_);
    CGAL_precondition(!std::isnan(cost) && cost != -std::numeric_limits<double>::infinity());
    unary_[p * l_ + l] = cost;
  }

  /// returns \f$ D_p(l) \f$.
  /// \pre `p < number_of_nodes()` and `l < number_of_labels()`.
  double unary(std::size_t p, std::size_t l) const
  {
    CGAL_precondition(p < n_ && l < l_);
    return unary_[p * l_ + l];
  }

  /// returns a pointer to the `L` contiguous unary costs of node `p`, valid for the lifetime of the object.
  const double* unary_costs(std::size_t p) const
  {
    CGAL_precondition(p < n_);
    return unary_.data() + p * l_;
  }
  /// @}

  /// \name Pairwise terms
  /// @{

  /// adds a label-pair table and returns its index. `table_L_by_L` is row-major: entry `a * L + b` is the cost
  /// of `p` labeled `a` next to `q` labeled `b`. Entries may be `+infinity` (forbidden pair).
  /// \pre `table_L_by_L.size() == L * L`, no entry is NaN or `-infinity`.
  std::size_t add_pair_table(const std::vector<double>& table_L_by_L)
  {
    CGAL_precondition(table_L_by_L.size() == l_ * l_);
    double max_abs = 0.;
    for(double v : table_L_by_L)
    {
      CGAL_precondition(!std::isnan(v) && v != -std::numeric_limits<double>::infinity());
      if(std::isfinite(v))
        max_abs = (std::max)(max_abs, std::abs(v));
    }
    tables_.insert(tables_.end(), table_L_by_L.begin(), table_L_by_L.end());
    table_max_abs_.push_back(max_abs);
    return table_max_abs_.size() - 1;
  }

  /// returns a pointer to the `L * L` entries of table `t` (row-major).
  /// The pointer is invalidated by the next `add_pair_table()`.
  const double* pair_table(std::size_t t) const
  {
    CGAL_precondition(t < table_max_abs_.size());
    return tables_.data() + t * l_ * l_;
  }

  /// returns the largest absolute value of the finite entries of table `t`.
  double pair_table_max_abs_finite(std::size_t t) const
  {
    CGAL_precondition(t < table_max_abs_.size());
    return table_max_abs_[t];
  }

  /// adds the pairwise term `weight * table(l_p, l_q)` between `p` and `q` and returns its index.
  /// \pre `p != q`, both are nodes, `table` is a table index, `weight` is finite and `>= 0`.
  std::size_t add_pair(std::size_t p, std::size_t q, double weight, std::size_t table)
  {
    CGAL_precondition(p < n_ && q < n_ && p != q);
    CGAL_precondition(table < table_max_abs_.size());
    CGAL_precondition(std::isfinite(weight) && weight >= 0.);
    pair_p_.push_back(static_cast<std::uint32_t>(p));
    pair_q_.push_back(static_cast<std::uint32_t>(q));
    pair_t_.push_back(static_cast<std::uint32_t>(table));
    pair_w_.push_back(weight);
    return pair_p_.size() - 1;
  }

  /// sets the weight of pairwise term `pair`.
  /// \pre `pair < number_of_pairs()`, `weight` is finite and `>= 0`.
  void set_pair_weight(std::size_t pair, double weight)
  {
    CGAL_precondition(pair < pair_w_.size());
    CGAL_precondition(std::isfinite(weight) && weight >= 0.);
    pair_w_[pair] = weight;
  }

  /// returns the first node of pairwise term `pair`.
  std::size_t pair_first(std::size_t pair) const { CGAL_precondition(pair < pair_p_.size()); return pair_p_[pair]; }
  /// returns the second node of pairwise term `pair`.
  std::size_t pair_second(std::size_t pair) const { CGAL_precondition(pair < pair_q_.size()); return pair_q_[pair]; }
  /// returns the weight of pairwise term `pair`.
  double pair_weight(std::size_t pair) const { CGAL_precondition(pair < pair_w_.size()); return pair_w_[pair]; }
  /// returns the table index of pairwise term `pair`.
  std::size_t pair_table_index(std::size_t pair) const { CGAL_precondition(pair < pair_t_.size()); return pair_t_[pair]; }

  /// returns the cost of pairwise term `pair` when its first node has label `a` and its second node label `b`:
  /// `weight * table[a][b]`, and `+infinity` when the table entry is `+infinity` (even when `weight == 0`).
  double pair_cost(std::size_t pair, std::size_t a, std::size_t b) const
  {
    CGAL_precondition(pair < pair_p_.size() && a < l_ && b < l_);
    const double v = tables_[(std::size_t(pair_t_[pair]) * l_ + a) * l_ + b];
    return v == std::numeric_limits<double>::infinity() ? v : pair_w_[pair] * v;
  }
  /// @}

  /// \name Evaluation
  /// @{

  /// returns the energy of `labels` by direct evaluation, `+infinity` when a forbidden label or label pair is used.
  /// \pre `labels.size() == number_of_nodes()` and every label is `< number_of_labels()`.
  double energy(const std::vector<std::size_t>& labels) const
  {
    CGAL_precondition(labels.size() == n_);
    double e = 0.;
    for(std::size_t p = 0; p < n_; ++p)
    {
      CGAL_precondition(labels[p] < l_);
      e += unary_[p * l_ + labels[p]];
    }
    for(std::size_t i = 0; i < pair_p_.size(); ++i)
      e += pair_cost(i, labels[pair_p_[i]], labels[pair_q_[i]]);
    return e;
  }

  /// returns `true` if `labels` has a finite energy.
  bool is_feasible(const std::vector<std::size_t>& labels) const
  {
    return std::isfinite(energy(labels));
  }
  /// @}

  /// \cond SKIP_IN_MANUAL
  // raw access for the solver
  const std::vector<std::uint32_t>& pair_first_nodes() const { return pair_p_; }
  const std::vector<std::uint32_t>& pair_second_nodes() const { return pair_q_; }
  const std::vector<std::uint32_t>& pair_tables() const { return pair_t_; }
  const std::vector<double>& pair_weights() const { return pair_w_; }
  const std::vector<double>& unary_data() const { return unary_; }
  const std::vector<double>& table_data() const { return tables_; }
  /// \endcond

private:
  std::size_t n_, l_;
  std::vector<double> unary_;          // n_ * l_
  std::vector<double> tables_;         // number_of_tables * l_ * l_
  std::vector<double> table_max_abs_;  // per table
  std::vector<std::uint32_t> pair_p_, pair_q_, pair_t_;
  std::vector<double> pair_w_;
};

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_MULTILABEL_ENERGY_H
