#pragma once
// Every evaluator over one tape (ir/tape.h), for the callers that use several: value
// (value_eval.h), gradient (gradient_eval.h), intervals (interval_eval.h). Each evaluator owns
// its scratch slots: construct one per thread; the Tape itself is shared read-only.

#include "runtime/eval/gradient_eval.h"
#include "runtime/eval/interval_eval.h"
#include "runtime/eval/value_eval.h"
