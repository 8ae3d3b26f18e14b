#include "motron/scenarios/report.h"

#include "motron/error.h"

namespace motron::scenarios {

std::string write_report(const ReportOptions& o) {
  throw Error(o.dir + ": report: not yet");
}

}  // namespace motron::scenarios
