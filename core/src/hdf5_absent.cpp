// Result::write_hdf5 in a build without libhdf5 (-DBLOCKSIM_WITH_HDF5=OFF, as in wheels): a
// clear error instead of the file. The Python package writes .h5 through h5py then.
#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"

namespace blocksim {

bool has_hdf5() { return false; }

void Result::write_hdf5(const std::string& path, int) const {
  throw Error(path + ": this blocksim was built without HDF5 (-DBLOCKSIM_WITH_HDF5=OFF)",
              "write .npz or .parquet (binary too), or from Python with h5py installed: "
              "result.write(\"" +
                  path + "\")");
}

}  // namespace blocksim
