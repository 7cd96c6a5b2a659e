// sectan::diagnosis: keeps Ceres' own log lines (glog: "Logging before InitGoogleLogging() is
// written to STDERR", rank-deficient covariances, failed evaluations) off stderr. The diagnosis
// reports every failed fit in its own words (an unusable candidate, a named error), so these
// lines only confuse. The tools call silence_solver_log() first; a program embedding the
// diagnosis that configures glog itself need not.
#pragma once

#include <ceres/ceres.h> // glog comes with Ceres (Debian's libceres-dev links libgoogle-glog)

#include <glog/logging.h>

namespace sectan::diagnosis {

/// Drops glog messages below FATAL. glog checks FLAGS_minloglevel before it writes anything,
/// initialised or not, and creates no log files unless InitGoogleLogging is called.
inline void silence_solver_log() { FLAGS_minloglevel = google::GLOG_FATAL; }

} // namespace sectan::diagnosis
