// sectan::diagnosis, all of it but the test-data generator (testing/synth.hpp): the pipeline
// run_diagnosis() and its reports. Layers, each including only those before it:
//   data/      trial CSV, named columns, derived columns, noise estimate
//   model/     nominal model, effects and channel terms, simulation, nominal envelope,
//              the recalibrated model file and its stepper simulation
//   fit/       Ceres fits, scoring, gap spans, resistance view, hold-out, ambiguity
//   pipeline/  options, diagnose() (leave-one-run-out stage), verdict, run_diagnosis()
//   report/    JSON, summary, HTML (gnuplot figures), the recalibrated model (--model-out),
//              output files (never destroying one)
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/data/derive.hpp>
#include <sectan/diagnosis/data/window.hpp>
#include <sectan/diagnosis/fit/solver_log.hpp>
#include <sectan/diagnosis/model/channels.hpp>
#include <sectan/diagnosis/model/maneuvering.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/diagnosis/model/priors.hpp>
#include <sectan/diagnosis/model/resimulate.hpp>
#include <sectan/diagnosis/model/surge_file.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/html.hpp>
#include <sectan/diagnosis/report/json.hpp>
#include <sectan/diagnosis/report/maneuvering.hpp>
#include <sectan/diagnosis/report/model_out.hpp>
#include <sectan/diagnosis/report/output.hpp>
#include <sectan/diagnosis/report/priors.hpp>
#include <sectan/diagnosis/report/summary.hpp>
