#include "summary_dict.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "report/run_outputs.hpp"

namespace py = pybind11;

namespace dfcov::python {

namespace {

// A file of our own in the temporary folder, removed when we are done with it. The summary
// writer only writes to a path, so a run without an output folder still goes through a file.
class ScratchFile {
 public:
  ScratchFile() {
    path_ = (std::filesystem::temp_directory_path() / "dfcov-summary-XXXXXX").string();
    const int fd = ::mkstemp(path_.data());
    if (fd < 0) throw std::runtime_error("cannot create a file for the summary in " + path_ + ": " + std::strerror(errno));
    ::close(fd);
  }
  ~ScratchFile() { ::unlink(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

py::dict summary_dict(const sim::Scenario& scenario, const sim::RunLog& log) {
  std::string text;
  {
    py::gil_scoped_release unlocked;
    const ScratchFile file;
    if (const std::string error = sim::write_summary_json(scenario, log, file.path()); !error.empty()) {
      throw std::runtime_error(error);
    }
    std::ifstream in(file.path());
    std::ostringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  return py::module_::import("json").attr("loads")(text).cast<py::dict>();
}

}  // namespace dfcov::python
