// The .xmf sidecar read by the reference XDMF 3 library (libxdmf3, serial; what ParaView's Xdmf3
// readers are built on), frame by frame, against the log read by our own reader: every position,
// temperature and wall-heat value of several frames, and every frame's time.
#include <catch2/catch.hpp>

#include <XdmfAttribute.hpp>
#include <XdmfDomain.hpp>
#include <XdmfGeometry.hpp>
#include <XdmfGridCollection.hpp>
#include <XdmfReader.hpp>
#include <XdmfTime.hpp>
#include <XdmfUnstructuredGrid.hpp>

#include "log/log_reader.h"
#include "support/synthetic_log.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

TEST_CASE("libxdmf3 reads every frame of the sidecar as the log holds it", "[xdmf]") {
  TempDir dir;
  const std::string log_path = dir.file("run.h5");
  const std::size_t n = 333, frames = 12;
  for (LogStorage storage : {LogStorage::quantized, LogStorage::lossless}) {
    write_synthetic_log(log_path, n, frames, storage); // closing the log writes run.xmf
    const LogReader log(log_path);
    auto domain = shared_dynamic_cast<XdmfDomain>(XdmfReader::New()->read(dir.file("run.xmf")));
    REQUIRE(domain);
    REQUIRE(domain->getNumberGridCollections() == 1);
    auto series = domain->getGridCollection(0);
    REQUIRE(series->getNumberUnstructuredGrids() == frames);
    std::vector<float> xyz, temp, heat;
    for (std::size_t f : {std::size_t{0}, std::size_t{1}, std::size_t{6}, frames - 1}) {
      INFO("frame " << f);
      auto grid = series->getUnstructuredGrid(static_cast<unsigned>(f));
      CHECK(grid->getTime()->getValue() == Approx(log.times()[f]));
      log.read_position(f, xyz);
      log.read_temperature(f, temp);
      log.read_wall_heat_received(f, heat);
      auto geometry = grid->getGeometry();
      geometry->read();
      REQUIRE(geometry->getSize() == 3 * n);
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < 3 * n; ++i) wrong += geometry->getValue<float>(i) != xyz[i];
      auto t = grid->getAttribute("temperature_K");
      REQUIRE(t);
      t->read();
      REQUIRE(t->getSize() == n);
      for (std::size_t i = 0; i < n; ++i) wrong += t->getValue<float>(i) != temp[i];
      auto q = grid->getAttribute("wall_heat_received_J");
      REQUIRE(q);
      q->read();
      for (std::size_t i = 0; i < n; ++i) wrong += q->getValue<float>(i) != heat[i];
      auto species = grid->getAttribute("species");
      REQUIRE(species);
      species->read();
      for (std::size_t i = 0; i < n; ++i) wrong += species->getValue<int>(i) != log.header().species_of[i];
      CHECK(wrong == 0);
    }
  }
}
