/// \file test_h5_chunks.cpp
/// \brief The run file's compressed datasets (dem/src/io/h5.cpp): chunks filtered on several threads and
/// stored with H5Dwrite_chunk hold the very bytes HDF5's own shuffle + deflate filters store through H5Dwrite,
/// chunk by chunk, and read back as the data written.
#include "h5.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../case/case_text.hpp"

namespace ssdrag::dem::io::h5 {
namespace {

/// Compressible, not trivial: a slow wave with a ramp (what positions and forces look like to deflate).
std::vector<double> wave(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<double>(i);
    v[i] = 1e-3 * std::sin(1e-3 * x) + 1e-9 * x;
  }
  return v;
}

/// Every stored chunk of a dataset: (offset along the first dimension, filter mask, bytes), in storage order.
struct StoredChunk {
  hsize_t row = 0;
  unsigned mask = 0;
  std::vector<unsigned char> bytes;
  bool operator==(const StoredChunk&) const = default;
};

std::vector<StoredChunk> stored_chunks(hid_t file, const std::string& name) {
  Handle ds = check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "open " + name);
  Handle space = check(H5Dget_space(ds), "get space");
  hsize_t n = 0;
  check(H5Dget_num_chunks(ds, space, &n), "count chunks");
  std::vector<StoredChunk> out;
  for (hsize_t k = 0; k < n; ++k) {
    hsize_t offset[3] = {0, 0, 0};
    unsigned mask = 0;
    haddr_t addr = 0;
    hsize_t size = 0;
    check(H5Dget_chunk_info(ds, space, k, offset, &mask, &addr, &size), "chunk info");
    StoredChunk c;
    c.row = offset[0];
    c.bytes.resize(size);
    std::uint32_t read_mask = 0;
    check(H5Dread_chunk(ds, H5P_DEFAULT, offset, &read_mask, c.bytes.data()), "read chunk");
    c.mask = read_mask;
    out.push_back(std::move(c));
  }
  return out;
}

/// The same dataset written through HDF5's filters (H5Dwrite), as write_dataset did before it compressed itself.
void write_through_filters(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                           hsize_t chunk_rows, const void* data) {
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "space");
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), "dcpl");
  std::vector<hsize_t> chunk = dims;
  chunk[0] = chunk_rows;
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "chunk");
  check(H5Pset_shuffle(dcpl), "shuffle");
  check(H5Pset_deflate(dcpl, 4), "deflate");
  Handle ds = check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create");
  check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write");
}

std::vector<double> read_doubles(hid_t file, const std::string& name, std::size_t n) {
  Handle ds = check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "open " + name);
  std::vector<double> v(n);
  check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

TEST(H5Chunks, ThreadedChunksAreTheBytesOfHdf5sOwnFilters) {
  const test::ScratchDir dir;
  const std::size_t rows = 50000;  // (rows, 3) doubles: 21845 rows per chunk, so two full chunks and a padded one
  const std::vector<double> pos = wave(3 * rows);
  std::vector<std::uint8_t> flags(rows);
  for (std::size_t i = 0; i < rows; ++i) flags[i] = static_cast<std::uint8_t>((i / 7) % 3);
  for (const int threads : {1, 3}) {
    const std::string path = dir.file("chunks" + std::to_string(threads) + ".h5");
    {
      Handle f = create_file(path);
      write_dataset(f, "position", H5T_NATIVE_DOUBLE, {rows, 3}, pos.data(), "m", true, threads);
      write_dataset(f, "fixed", H5T_NATIVE_UINT8, {rows}, flags.data(), "1", true, threads);
      write_through_filters(f, "position_hdf5", H5T_NATIVE_DOUBLE, {rows, 3}, 65536 / 3, pos.data());
      write_through_filters(f, "fixed_hdf5", H5T_NATIVE_UINT8, {rows}, rows, flags.data());  // one chunk
    }
    Handle f = open_file(path, false);
    const std::vector<StoredChunk> ours = stored_chunks(f, "position"), theirs = stored_chunks(f, "position_hdf5");
    ASSERT_EQ(ours.size(), 3U) << threads;
    EXPECT_EQ(ours, theirs) << "threads " << threads;
    for (const StoredChunk& c : ours) {
      EXPECT_EQ(c.mask, 0U);                        // both filters applied
      EXPECT_LT(c.bytes.size(), 21845U * 24U);      // and deflate stored less than the chunk's 524,280 bytes
    }
    EXPECT_EQ(stored_chunks(f, "fixed"), stored_chunks(f, "fixed_hdf5")) << "1-byte elements: no shuffle";
    EXPECT_EQ(read_doubles(f, "position", pos.size()), pos);
  }
}

TEST(H5Chunks, AppendsFromChunkBoundariesAndFromWithinAChunkReadBack) {
  const test::ScratchDir dir;
  const std::string path = dir.file("append.h5");
  const hsize_t chunk = 16384;
  const std::vector<double> v = wave(3 * 90000);
  {
    Handle f = create_file(path);
    // Aligned appends (chunks filtered here, on two threads), then one from within the last chunk (HDF5's
    // H5Dwrite reads that chunk back through the filters and stores it again).
    Appendable a(f, "big", H5T_NATIVE_DOUBLE, {3}, chunk, "N", 2);
    a.append(v.data(), 2 * chunk);
    a.append(v.data() + 3 * 2 * chunk, 40000 - 2 * chunk);
    a.append(v.data() + 3 * 40000, 50000);
    write_through_filters(f, "big_hdf5", H5T_NATIVE_DOUBLE, {40000, 3}, chunk, v.data());
  }
  Handle f = open_file(path, false);
  EXPECT_EQ(read_doubles(f, "big", v.size()), v);
  // The chunks of the first 40000 rows, written by whole-chunk appends, are HDF5's own.
  std::vector<StoredChunk> ours = stored_chunks(f, "big");
  ours.resize(2);
  std::vector<StoredChunk> theirs = stored_chunks(f, "big_hdf5");
  theirs.resize(2);
  EXPECT_EQ(ours, theirs);
}

TEST(H5Chunks, ChunksFromWithinAChunkAreRefusedByName) {
  const test::ScratchDir dir;
  Handle f = create_file(dir.file("refused.h5"));
  Appendable a(f, "series", H5T_NATIVE_DOUBLE, {}, 16, "s", 2);
  const std::vector<double> v = wave(40);
  a.append(v.data(), 16);
  try {
    write_chunks(a.id(), "series", v.data(), sizeof(double), sizeof(double), 8, 16, 16, 2);
    FAIL() << "row 8 is inside a chunk of 16";
  } catch (const RunFileError& e) {
    EXPECT_NE(std::string(e.what()).find("series from row 8 (chunks of 16 rows)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ssdrag::dem::io::h5
