#pragma once
// KPIECE1, BKPIECE1 and LBKPIECE1 with every RNG seeded per plan. Private to mpbench_frontend
// (it includes OMPL).
//
// Besides the planner's own rng_ (seeded by Seeded<>), each KPIECE planner chooses the cell and
// the motion to expand with the RNG of its Discretization, a private member that OMPL 1.5 offers
// no way to seed, so two plans with the same seed grew different trees. The one standard way to
// reach a private member without changing OMPL is an explicit template instantiation, where
// access checks do not apply ([temp.spec]/6 of C++20): Expose below records a pointer to
// Discretization<Motion>::rng_ that the planner then seeds.
#include <cstdint>

#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/Discretization.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_support.hpp"

namespace mpb::ompl_geometric {

// The planner's Motion type (protected in OMPL, named here from a derived class).
template <typename Planner>
struct MotionOf : Planner {
  using type = typename Planner::Motion;
};

template <typename Planner>
using DiscretizationOf = ompl::geometric::Discretization<typename MotionOf<Planner>::type>;

// One tag per planner: member_of(tag) returns the pointer to its Discretization's rng_.
struct Kpiece1Rng {
  using type = ompl::RNG DiscretizationOf<ompl::geometric::KPIECE1>::*;
  friend type member_of(Kpiece1Rng);
};
struct Bkpiece1Rng {
  using type = ompl::RNG DiscretizationOf<ompl::geometric::BKPIECE1>::*;
  friend type member_of(Bkpiece1Rng);
};
struct Lbkpiece1Rng {
  using type = ompl::RNG DiscretizationOf<ompl::geometric::LBKPIECE1>::*;
  friend type member_of(Lbkpiece1Rng);
};

template <typename Tag, typename Tag::type Member>
struct Expose {
  friend typename Tag::type member_of(Tag) { return Member; }
};

template struct Expose<Kpiece1Rng, &DiscretizationOf<ompl::geometric::KPIECE1>::rng_>;
template struct Expose<Bkpiece1Rng, &DiscretizationOf<ompl::geometric::BKPIECE1>::rng_>;
template struct Expose<Lbkpiece1Rng, &DiscretizationOf<ompl::geometric::LBKPIECE1>::rng_>;

template <typename Tag, typename Disc>
void seed_discretization(Disc& disc, std::uint_fast32_t seed) {
  (disc.*member_of(Tag{})).setLocalSeed(seed);
}

// KPIECE1: one discretization; the bidirectional ones: one per tree.
class SeededKpiece1 : public ompl_support::Seeded<ompl::geometric::KPIECE1> {
 public:
  SeededKpiece1(const ompl::base::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : Seeded(si, seed) {
    seed_discretization<Kpiece1Rng>(disc_, ompl_support::local_seed(seed, 1));
  }
};

template <typename Planner, typename Tag>
class SeededBidirectionalKpiece : public ompl_support::Seeded<Planner> {
 public:
  SeededBidirectionalKpiece(const ompl::base::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : ompl_support::Seeded<Planner>(si, seed) {
    seed_discretization<Tag>(this->dStart_, ompl_support::local_seed(seed, 1));
    seed_discretization<Tag>(this->dGoal_, ompl_support::local_seed(seed, 2));
  }
};

}  // namespace mpb::ompl_geometric
