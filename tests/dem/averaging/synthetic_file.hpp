#pragma once
// Writes the synthetic run of synthetic.hpp as a run file (the io layout of issue 3: root attributes, /force,
// optional /snapshots) with the on-the-fly averaging added, as the run program would.
#include <hdf5.h>

#include <string>
#include <vector>

#include "synthetic.hpp"

namespace synthetic {

inline void h5_string_attr(hid_t loc, const char* name, const std::string& v) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = v.c_str();
  H5Awrite(a, type, &p);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

inline void h5_attr(hid_t loc, const char* name, hid_t type, const void* v) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, v);
  H5Aclose(a);
  H5Sclose(space);
}

template <class T>
void h5_dataset(hid_t loc, const char* name, hid_t type, const std::vector<T>& v, std::vector<hsize_t> dims) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(space);
}

inline std::vector<double> h5_read(const std::string& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  std::vector<double> v;
  if (ds >= 0) {
    const hid_t sp = H5Dget_space(ds);
    v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
    H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return v;
}

/// The run file: per-step force, the averaging written by Averager::write, snapshots at `snapshot_steps`.
inline av::Results write_run_file(const std::string& path, const std::vector<std::uint64_t>& snapshot_steps = {}) {
  av::Averager a(config());
  feed(a, 1, steps);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  h5_string_attr(f, "case_toml", case_text);
  h5_attr(f, "time_step", H5T_NATIVE_DOUBLE, &dt);
  h5_attr(f, "steps", H5T_NATIVE_UINT64, &steps);
  const hid_t g = H5Gcreate2(f, "force", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<double> t, big, c;
  for (std::uint64_t s = 1; s <= steps; ++s) {
    const std::size_t w = static_cast<std::size_t>((s - 1) / 1000);
    const double gw = G(w);
    t.push_back(static_cast<double>(s) * dt);
    const bool odd = s % 2 == 1;
    big.insert(big.end(), {odd ? 0.6 * gw : 0.0, 0.0, odd ? -2.0 * gw : 0.0});
    c.push_back(odd ? 4.0 : 0.0);
  }
  h5_dataset(g, "time", H5T_NATIVE_DOUBLE, t, {steps});
  h5_dataset(g, "big", H5T_NATIVE_DOUBLE, big, {steps, 3});
  h5_dataset(g, "contacts", H5T_NATIVE_DOUBLE, c, {steps});
  H5Gclose(g);
  if (!snapshot_steps.empty()) {
    const hid_t sg = H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (std::size_t k = 0; k < snapshot_steps.size(); ++k) {
      const hid_t one = H5Gcreate2(sg, std::to_string(k).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      const std::uint64_t step = snapshot_steps[k];
      h5_attr(one, "step", H5T_NATIVE_UINT64, &step);
      const ssdrag::dem::ParticleState p = state(static_cast<std::size_t>((step - 1) / 1000));
      const hsize_t n = p.id.size();
      std::vector<double> pos, vel;
      for (std::size_t i = 0; i < n; ++i) {
        pos.insert(pos.end(), {p.position_m[i].x, p.position_m[i].y, p.position_m[i].z});
        vel.insert(vel.end(), {p.velocity_m_s[i].x, p.velocity_m_s[i].y, p.velocity_m_s[i].z});
      }
      h5_dataset(one, "position", H5T_NATIVE_DOUBLE, pos, {n, 3});
      h5_dataset(one, "velocity", H5T_NATIVE_DOUBLE, vel, {n, 3});
      h5_dataset(one, "diameter", H5T_NATIVE_DOUBLE, p.diameter_m, {n});
      h5_dataset(one, "density", H5T_NATIVE_DOUBLE, p.density_kg_m3, {n});
      h5_dataset(one, "fixed", H5T_NATIVE_UINT8, p.fixed, {n});
      H5Gclose(one);
    }
    H5Gclose(sg);
  }
  a.write(f);
  H5Fclose(f);
  return a.results();
}

}  // namespace synthetic
