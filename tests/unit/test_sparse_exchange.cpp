// nearbed::sparseExchange (cfdem_coupling/coupling/sparseExchange): the non-blocking consensus
// exchange of Hoefler, Siebert & Lumsdaine (2010) delivers every buffer once to its rank and
// nothing else, counts the bytes sent to other ranks, moves a rank's buffer to itself without
// sending it, and keeps consecutive exchanges apart. Run on 1 and 2 ranks (and more).
#include <gtest/gtest.h>
#include <mpi.h>

#include "sparseExchange.H"

namespace {

int rank() { int r; MPI_Comm_rank(MPI_COMM_WORLD, &r); return r; }
int size() { int n; MPI_Comm_size(MPI_COMM_WORLD, &n); return n; }

// The buffer that rank `from` sends to rank `to` in round k: its length and values are known
// to both sides, so that the receiver checks them without a second message
std::vector<double> payload(int from, int to, int k)
{
  std::vector<double> b(1 + (from + 2 * to + k) % 4);
  for (size_t i = 0; i < b.size(); ++i) b[i] = 1000.0 * from + 10.0 * to + k + 0.125 * i;
  return b;
}

}  // namespace

TEST(SparseExchange, EveryBufferArrivesOnceFromItsSender)
{
  MPI_Comm comm;
  MPI_Comm_dup(MPI_COMM_WORLD, &comm);
  nearbed::sparseExchange ex(comm, 7);
  const int me = rank(), n = size();
  for (int k = 0; k < 5; ++k) {        // consecutive exchanges, tags alternating
    nearbed::sparseExchange::buffers send;
    long long bytes = 0;
    for (int to = 0; to < n; ++to) {
      if ((me + to + k) % 3 == 0) continue;        // a sparse pattern: some pairs send nothing
      send[to] = payload(me, to, k);
      if (to != me) bytes += static_cast<long long>(send[to].size() * sizeof(double));
    }
    ex.resetBytes();
    const nearbed::sparseExchange::buffers recv = ex.exchange(send);
    EXPECT_EQ(ex.bytesSent(), bytes);
    for (int from = 0; from < n; ++from) {
      const bool sent = (from + me + k) % 3 != 0;
      const auto it = recv.find(from);
      ASSERT_EQ(it != recv.end(), sent) << "round " << k << " from " << from;
      if (sent) EXPECT_EQ(it->second, payload(from, me, k)) << "round " << k << " from " << from;
    }
  }
  MPI_Comm_free(&comm);
}

TEST(SparseExchange, NothingToSendReceivesNothing)
{
  MPI_Comm comm;
  MPI_Comm_dup(MPI_COMM_WORLD, &comm);
  nearbed::sparseExchange ex(comm, 11);
  nearbed::sparseExchange::buffers send;
  EXPECT_TRUE(ex.exchange(send).empty());
  EXPECT_EQ(ex.bytesSent(), 0);
  MPI_Comm_free(&comm);
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // only rank 0 prints the results
  if (rank() != 0) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
