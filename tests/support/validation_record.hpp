// One row of docs/validation.md, checked and recorded by the test that
// measures it. Each call both asserts the tolerance and appends the row to
// the run's records (QUAKERAIL_VALIDATION_RECORDS, one JSON-lines file per
// test), from which tools/validation_report.py generates the document's
// tables; the test `validation.report_is_current` fails when the committed
// document differs from what the suite measured (docs/validation.md, "How
// this document is made").
#pragma once

#include <string>

namespace quakerail::testing {

/// Where an expected value comes from.
enum class Reference {
  ClosedForm,  ///< a formula, evaluated in the test (not with the code's own laws)
  Published,   ///< a published table, figure or benchmark value, typed in
  PeerCode,    ///< another program (SciPy, CalculiX, …) run in or for the test
  CrossCheck,  ///< another computation of this program (the other engine, the linearisation): agreement, not proof
  Regression,  ///< pinned from an earlier run of this code ("regression: pinned from <commit>")
};

struct ValidationCase {
  std::string table;     ///< which generated table of docs/validation.md, e.g. "A", "F-example-1"
  std::string id;        ///< the row's case, unique within its table, e.g. "A1 Hertz, a (longitudinal)"
  double expected = 0.0;
  double obtained = 0.0;
  std::string unit;      ///< as printed ("mm", "km/h", "" for a pure number)
  double tolerance = 0.0;
  bool relative = true;  ///< tolerance as a fraction of |expected|; else absolute, in `unit`
  Reference reference = Reference::ClosedForm;
  std::string source;    ///< the reference: "Johnson (1985) eq. 4.2", "regression: pinned from 1a2b3c4"
  int digits = 4;        ///< significant digits printed for expected and obtained
};

/// EXPECTs |obtained − expected| ≤ tolerance (·|expected| when relative) and a
/// finite obtained value, and records the row for the report. Returns whether
/// the case passed.
bool expect_case(const ValidationCase& c);

}  // namespace quakerail::testing
