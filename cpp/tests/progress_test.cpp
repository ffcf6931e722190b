// The progress line: its wording, its estimate, and counting from several threads.
#include "core/progress.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "mesh/refine.h"
#include "mesh/synth.h"

namespace tetcast {
namespace {

TEST(Progress, DescribesShareTotalElapsedAndWhatIsLeft) {
  EXPECT_EQ(DescribeProgress(1218, 2900, "visible faces", 12.0), "42% of 2,900 visible faces, 12 s, about 17 s left");
  // Below 1% done there is no estimate; when done, none either.
  EXPECT_EQ(DescribeProgress(5, 1000, "rows", 3.0), "0% of 1,000 rows, 3 s");
  EXPECT_EQ(DescribeProgress(1000, 1000, "rows", 300.0), "100% of 1,000 rows, 5 min");
  // A count past the total (a renderer that counts a unit twice) is shown as done, never above 100%.
  EXPECT_EQ(DescribeProgress(1200, 1000, "rows", 4.0), "100% of 1,000 rows, 4 s");
  EXPECT_EQ(DescribeProgress(0, 0, "rows", 4.0), "4 s");
  EXPECT_EQ(DescribeProgress(7, 1234567, "tets", 1.0), "0% of 1,234,567 tets, 1 s");
}

TEST(Progress, CountsFromManyThreadsAndRestarts) {
  Progress p;
  p.Start(4000, "tets");
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t)
    workers.emplace_back([&p] {
      for (int i = 0; i < 1000; ++i) p.Add();
    });
  for (auto& w : workers) w.join();
  EXPECT_EQ(p.Done(), 4000u);
  EXPECT_EQ(p.Unit(), "tets");
  p.Start(10, "rows");
  EXPECT_EQ(p.Done(), 0u);
  EXPECT_EQ(p.Total(), 10u);
}

TEST(Progress, RefineCountsEveryTetOfEveryLevel) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  Progress p;
  {
    // Not a terminal under ctest: the display stays silent, and must still start and stop cleanly.
    const ProgressDisplay display("refine", p, true, 0.0);
    Refine(mesh, 2, &p);
  }
  EXPECT_EQ(p.Total(), mesh.tets.size() * 9);  // n at the first level, 8n at the second
  EXPECT_EQ(p.Done(), p.Total());
}

}  // namespace
}  // namespace tetcast
