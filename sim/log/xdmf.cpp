// XDMF 3 description of a log's run frames: ParaView (Xdmf3 reader) opens the .xmf as a time
// series of points with temperature, radius and species, reading the HDF5 datasets in place.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "log/log_reader.h"
#include "log/log_schema.h"
#include "log/log_writer.h"
#include "common/output_path.h"
#include "common/text_escape.h"

namespace tumble {
namespace fs = std::filesystem;
namespace ls = log_schema;

void write_xdmf(const std::string& log_path, bool replace) {
  const LogReader log(log_path);
  const std::size_t n = log.particle_count(), frames = log.frame_count();
  const std::string h5 = markup_escaped(fs::path(log_path).filename().string());
  const std::string run = std::string(ls::particles) + "/" + ls::run_group + "/";
  fs::path out = xdmf_path_of(log_path);
  write_text_file(out.string(), replace, "XDMF sidecar", [&](std::ostream& x) {
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"beads\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    // One frame of a [frames][N](x3) dataset in XDMF 3's HDF hyperslab form, PATH|START:STRIDE:COUNT:DIMS
    // (what libxdmf3, under ParaView's Xdmf3 readers, reads; its ItemType="HyperSlab" DataItems
    // read every frame as frame 0).
    auto slab = [&](std::size_t f, const std::string& dataset, std::size_t comps) {
      std::ostringstream dims, start, stride, count, all;
      dims << n, start << f << " 0", stride << "1 1", count << "1 " << n, all << frames << " " << n;
      if (comps > 1) dims << " " << comps, start << " 0", stride << " 1", count << " " << comps, all << " " << comps;
      std::ostringstream s;
      s << "<DataItem Dimensions=\"" << dims.str() << "\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">" << h5 << ":"
        << markup_escaped(dataset) << "|" << start.str() << ":" << stride.str() << ":" << count.str() << ":" << all.str() << "</DataItem>";
      return s.str();
    };
    for (std::size_t f = 0; f < frames; ++f) {
      x << "   <Grid Name=\"frame_" << f << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << log.times()[f] << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">" << slab(f, run + ls::position + "/value", 3) << "</Geometry>\n";
      // Every scalar per-bead series of values (temperature, the heat from the walls, ...), named with its unit.
      for (const BeadSeries& b : log.header().bead_series)
        if (b.shape == SeriesShape::scalar && !b.counts)
          x << "    <Attribute Name=\"" << markup_escaped(b.name + "_" + b.unit) << "\" AttributeType=\"Scalar\" Center=\"Node\">"
            << slab(f, run + b.name + "/value", 1) << "</Attribute>\n";
      x
        << "    <Attribute Name=\"radius_m\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << n
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << run << ls::radius
        << "</DataItem></Attribute>\n"
        << "    <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"" << n
        << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << h5 << ":" << run << ls::species
        << "</DataItem></Attribute>\n"
        << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  });
}

} // namespace tumble
