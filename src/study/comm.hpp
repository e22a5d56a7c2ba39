// The study layer's view of MPI (private: MPI is a private dependency of the library). Built with
// FXSMC_WITH_MPI and launched by mpirun, world() is MPI_COMM_WORLD; otherwise one rank whose
// collectives return their input. Used by sweep (runs sharded across ranks, rank 0 writes) and
// tune (candidates sharded, every rank runs the same optimiser on the gathered results).
#pragma once

#include <string>
#include <vector>

#include "fxsmc/study/sweep.hpp"

#ifdef FXSMC_HAVE_MPI
#include <mpi.h>
#endif

namespace fxsmc::detail {

struct Comm {
  int rank{0}, size{1};
#ifdef FXSMC_HAVE_MPI
  bool mpi{false};
#endif
  [[nodiscard]] bool root() const { return rank == 0; }

  /// Rank 0's string on every rank.
  void bcast_string(std::string& s) const {
#ifdef FXSMC_HAVE_MPI
    if (!mpi) return;
    long n = static_cast<long>(s.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    s.resize(static_cast<std::size_t>(n));
    if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
#else
    (void)s;
#endif
  }
  /// Rank 0's values on every rank.
  void bcast_longs(std::vector<long>& v) const {
#ifdef FXSMC_HAVE_MPI
    if (!mpi) return;
    long n = static_cast<long>(v.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    v.resize(static_cast<std::size_t>(n));
    if (n > 0) MPI_Bcast(v.data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
#else
    (void)v;
#endif
  }
  /// Every rank's string, in rank order: on rank 0 only (`all` = false; the others get none) or
  /// on every rank (`all` = true).
  [[nodiscard]] std::vector<std::string> gather(const std::string& mine, bool all = false) const {
#ifdef FXSMC_HAVE_MPI
    if (mpi) {
      int n = static_cast<int>(mine.size());
      const auto ranks = static_cast<std::size_t>(size);
      std::vector<int> sizes(ranks), displs(ranks);
      if (all)
        MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
      else
        MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
      const bool here = all || root();
      std::string buf;
      if (here) {
        int acc = 0;
        for (std::size_t r = 0; r < ranks; ++r) {
          displs[r] = acc;
          acc += sizes[r];
        }
        buf.resize(static_cast<std::size_t>(acc));
      }
      if (all)
        MPI_Allgatherv(mine.data(), n, MPI_CHAR, buf.data(), sizes.data(), displs.data(), MPI_CHAR,
                       MPI_COMM_WORLD);
      else
        MPI_Gatherv(mine.data(), n, MPI_CHAR, buf.data(), sizes.data(), displs.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD);
      std::vector<std::string> out;
      if (here) {
        for (std::size_t r = 0; r < ranks; ++r) {
          out.push_back(
              buf.substr(static_cast<std::size_t>(displs[r]), static_cast<std::size_t>(sizes[r])));
        }
      }
      return out;
    }
#endif
    (void)all;
    return {mine};
  }
  /// True on every rank when `flag` is true on any.
  [[nodiscard]] bool any(bool flag) const {
#ifdef FXSMC_HAVE_MPI
    if (mpi) {
      int in = flag ? 1 : 0, out = 0;
      MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return out != 0;
    }
#endif
    return flag;
  }
};

/// MPI_COMM_WORLD when mpi_active() (study/sweep.hpp), else one rank.
[[nodiscard]] inline Comm world() {
  Comm c;
#ifdef FXSMC_HAVE_MPI
  if (mpi_active()) {
    c.mpi = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size);
  }
#endif
  return c;
}

}  // namespace fxsmc::detail
