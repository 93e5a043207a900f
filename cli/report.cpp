#include "cli/report.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include "report/model.h"
#include "report/report.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

std::string self_exe(const Options& o) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return p.string();
  return o.argv.empty() ? "blocksim" : o.argv.front();
}

/// The report file given (--report-file), else the default one; without either, a report on
/// --facts files alone has the built-in title and introduction.
report::Model model_of(const Options& o) {
  if (o.report_file) return report::load_model(*o.report_file);
  const std::string file = report::kDefaultModelFile;
  std::error_code ec;
  if (fs::exists(file, ec)) return report::load_model(file);
  if (!o.facts.empty()) return report::builtin_model();
  throw std::runtime_error("report: no report file " + file +
                           " (the documents to check, their facts files and experiments): run it "
                           "from the repository root, or give --report-file FILE or --facts FILE");
}

}  // namespace

int cmd_report(const Options& o) {
  report::Settings s;
  s.out = o.out.value_or(s.out);
  s.facts = o.facts;
  s.include_paths = o.include_paths;
  s.jobs = o.report_jobs.value_or(s.jobs);
  s.quiet = o.quiet;
  s.exe = self_exe(o);
  return report::build_report(model_of(o), s);
}

}  // namespace cli
