// Calls: the built-ins of lang/builtins.h and user defs (inlined at the call site).

#include <algorithm>

#include "lang/builtins.h"
#include "lang/kinematics.h"
#include "lang/lowerer.h"

namespace lc::lang {

using runtime::Op;

namespace {

constexpr int kMaxDefDepth = 64;

bool isAngleFunction(BuiltinId id) {
  return id == BuiltinId::kSin || id == BuiltinId::kCos || id == BuiltinId::kTan;
}

}  // namespace

bool isExtremumCall(const Expr& e) {
  if (e.kind != ExprKind::kCall) return false;
  const Builtin* b = findBuiltin(e.text);
  return b && (b->id == BuiltinId::kMaxOverQ || b->id == BuiltinId::kMinOverQ);
}

Value Lowerer::lowerCall(const Expr& e, const Bindings* b, const LowerContext& ctx) {
  if (isExtremumCall(e)) {  // a param's whole value is handled by computeParam
    return extremumOutsideParam(e, *findBuiltin(e.text), {});
  }
  std::vector<Value> args;
  bool ok = true;
  for (const ExprPtr& a : e.args) {
    args.push_back(lower(*a, b, ctx));
    ok = ok && args.back().ok();
  }
  const Builtin* builtin = findBuiltin(e.text);
  const Symbol* sym = builtin ? nullptr : env_.symbols->find(e.text);
  if (!ok || (!builtin && (!sym || sym->kind != SymbolKind::kDef))) return Value::error();
  if (builtin) {
    const int n = static_cast<int>(args.size());
    if (n < builtin->min_args || (builtin->max_args >= 0 && n > builtin->max_args)) {
      return Value::error();  // reported by the resolver
    }
    return lowerBuiltin(e, *builtin, args);
  }
  if (env_.symbols->isCyclic(e.text) || sym->def->params.size() != args.size()) {
    return Value::error();  // reported by the resolver
  }
  return lowerDef(e, *sym->def, std::move(args));
}

Value Lowerer::lowerDef(const Expr& e, const DefItem& def, std::vector<Value> args) {
  if (def_depth_ >= kMaxDefDepth) {
    error(e.op_range, "defs nest too deeply here (more than " + std::to_string(kMaxDefDepth) +
                          " calls inside each other)");
    return Value::error();
  }
  // Lexical scope: the body sees the globals and its own parameters, not the caller's locals.
  Bindings locals;
  for (std::size_t i = 0; i < args.size(); ++i) {
    locals.values.emplace_back(def.params[i].text, std::move(args[i]));
  }
  if (def_depth_ == 0) outer_call_ = &e;
  ++def_depth_;
  const Value v = lower(*def.body, &locals, LowerContext{});
  if (--def_depth_ == 0) outer_call_ = nullptr;
  return v;
}

Lowerer::BuiltinLowering Lowerer::builtinLowering(BuiltinId id) {
  switch (id) {
    case BuiltinId::kSin:
    case BuiltinId::kCos:
    case BuiltinId::kTan:
    case BuiltinId::kAsin:
    case BuiltinId::kAcos:
    case BuiltinId::kAtan:
    case BuiltinId::kSqrt:
    case BuiltinId::kExp:
    case BuiltinId::kLog:
    case BuiltinId::kAbs:
      return &Lowerer::lowerElementary;
    case BuiltinId::kAtan2:
      return &Lowerer::lowerAtan2;
    case BuiltinId::kMin:
    case BuiltinId::kMax:
      return &Lowerer::lowerMinMax;
    case BuiltinId::kNorm:
      return &Lowerer::lowerNorm;
    case BuiltinId::kDot:
      return &Lowerer::lowerDot;
    case BuiltinId::kCross:
      return &Lowerer::lowerCross;
    case BuiltinId::kPosition:
    case BuiltinId::kFrame:
      return &Lowerer::lowerKinematics;
    case BuiltinId::kXOf:
    case BuiltinId::kYOf:
    case BuiltinId::kZOf:
      return &Lowerer::lowerCoordinate;
    case BuiltinId::kRotation:
      return &Lowerer::lowerRotation;
    case BuiltinId::kAxis:
      return &Lowerer::lowerAxis;
    case BuiltinId::kAngleBetween:
      return &Lowerer::lowerAngleBetween;
    case BuiltinId::kSegmentDistance:
    case BuiltinId::kSegmentsDistance:
      return &Lowerer::lowerGeometry;
    case BuiltinId::kMaxOverQ:
    case BuiltinId::kMinOverQ:
      return &Lowerer::extremumOutsideParam;
  }
  return &Lowerer::extremumOutsideParam;
}

Value Lowerer::lowerBuiltin(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  return (this->*builtinLowering(fn.id))(e, fn, args);
}

Value Lowerer::extremumOutsideParam(const Expr& e, const Builtin&, const std::vector<Value>&) {
  error(e.range, e.text + "(...) can only be the whole value of a param, as in `param d_max = " +
                     e.text + "(norm(position(q) - goal))`");
  return Value::error();
}

bool Lowerer::expectKind(const Expr& e, const Builtin& fn, const std::vector<Value>& args,
                         std::size_t i, Value::Kind kind, const char* what) {
  if (args[i].kind == kind) return true;
  error(e.arg(i).range,
        std::string(fn.name) + " expects " + what + ", got " + args[i].shapePhrase());
  return false;
}

bool Lowerer::expectNotAngle(const Expr& e, const Builtin& fn, std::size_t i, Elem x) {
  if (x.dim != Dim::kAngle) return true;
  error(e.arg(i).range, std::string(fn.name) +
                            " expects a number, not an angle; divide the angle by 1deg or 1rad "
                            "to make it a number");
  return false;
}

// sin, cos, tan (of an angle; a number without unit is degrees), asin, acos, atan (to an
// angle), sqrt, exp, log and abs: one scalar in, one out.
Value Lowerer::lowerElementary(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectKind(e, fn, args, 0, Value::Kind::kScalar, "a scalar")) return Value::error();
  Elem x = args[0].elem();
  static const std::map<BuiltinId, Op> kOps = {
      {BuiltinId::kSin, Op::kSin},   {BuiltinId::kCos, Op::kCos},   {BuiltinId::kTan, Op::kTan},
      {BuiltinId::kAsin, Op::kAsin}, {BuiltinId::kAcos, Op::kAcos}, {BuiltinId::kAtan, Op::kAtan},
      {BuiltinId::kSqrt, Op::kSqrt}, {BuiltinId::kExp, Op::kExp},   {BuiltinId::kLog, Op::kLog},
      {BuiltinId::kAbs, Op::kAbs}};
  Dim result = Dim::kScalar;
  if (isAngleFunction(fn.id)) {
    if (x.dim == Dim::kScalar || x.dim == Dim::kLength) {
      error(e.arg(0).range,
            std::string(fn.name) + " expects an angle, got " + dimPhrase(x.dim) +
                (x.dim == Dim::kScalar ? "; multiply it by 1rad if it is in radians" : ""));
      return Value::error();
    }
    x = ops_.withDim(x, Dim::kAngle);  // a number without unit is degrees
  } else if (fn.id == BuiltinId::kAbs) {
    result = x.dim;
  } else {
    if (!expectNotAngle(e, fn, 0, x)) return Value::error();
    const bool gives_angle =
        fn.id == BuiltinId::kAsin || fn.id == BuiltinId::kAcos || fn.id == BuiltinId::kAtan;
    result = gives_angle ? Dim::kAngle : x.dim == Dim::kFree ? Dim::kFree : Dim::kScalar;
  }
  return Value::scalar(ops_.unary(kOps.at(fn.id), x, result, site(e)));
}

Value Lowerer::lowerAtan2(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectKind(e, fn, args, 0, Value::Kind::kScalar, "scalars") ||
      !expectKind(e, fn, args, 1, Value::Kind::kScalar, "scalars")) {
    return Value::error();
  }
  const Site s = site(e);
  Elem y = args[0].elem(), x = args[1].elem();
  if (!expectNotAngle(e, fn, 0, y) || !expectNotAngle(e, fn, 1, x) ||
      !ops_.unify(y, x, "pass to atan2", s)) {
    return Value::error();
  }
  return Value::scalar(ops_.binary(Op::kAtan2, y, x, Dim::kAngle, s));
}

Value Lowerer::lowerMinMax(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!expectKind(e, fn, args, i, Value::Kind::kScalar, "scalars")) return Value::error();
  }
  const Site s = site(e);
  const bool is_min = fn.id == BuiltinId::kMin;
  Elem acc = args[0].elem();
  for (std::size_t i = 1; i < args.size(); ++i) {
    Elem x = args[i].elem();
    if (!ops_.unify(acc, x, is_min ? "take the minimum of" : "take the maximum of", s)) {
      return Value::error();
    }
    acc = ops_.binary(is_min ? Op::kMin : Op::kMax, acc, x, acc.dim, s);
  }
  return Value::scalar(acc);
}

Value Lowerer::lowerNorm(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectKind(e, fn, args, 0, Value::Kind::kVector, "a vector")) return Value::error();
  const Site s = site(e);
  std::vector<Elem> v = args[0].elems;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!ops_.unify(v[0], v[i], "take the norm of", s)) return Value::error();
  }
  for (std::size_t i = 1; i < v.size(); ++i) v[i] = ops_.withDim(v[i], v[0].dim);
  const Dim d = v[0].dim;
  if (v.size() == 1) return Value::scalar(ops_.unary(Op::kAbs, v[0], d, s));
  Elem sum = ops_.unary(Op::kSqr, v[0], d, s);
  for (std::size_t i = 1; i < v.size(); ++i) {
    sum = ops_.binary(Op::kAdd, sum, ops_.unary(Op::kSqr, v[i], d, s), d, s);
  }
  return Value::scalar(ops_.unary(Op::kSqrt, sum, d, s));
}

bool Lowerer::expectVectorPair(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectKind(e, fn, args, 0, Value::Kind::kVector, "vectors") ||
      !expectKind(e, fn, args, 1, Value::Kind::kVector, "vectors")) {
    return false;
  }
  const bool cross = fn.id == BuiltinId::kCross;
  if (args[0].rows == args[1].rows && (!cross || args[0].rows == 3)) return true;
  error(e.op_range, std::string(fn.name) + " expects " +
                        (cross ? "two vectors of 3" : "vectors of one length") + ", got " +
                        args[0].shapePhrase() + " and " + args[1].shapePhrase());
  return false;
}

Value Lowerer::lowerDot(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectVectorPair(e, fn, args)) return Value::error();
  const Site s = site(e);
  const Value& a = args[0];
  const Value& c = args[1];
  std::optional<Elem> sum = ops_.mulElems(a.elems[0], c.elems[0], s);
  for (uint32_t i = 1; sum && i < a.rows; ++i) {
    const auto t = ops_.mulElems(a.elems[i], c.elems[i], s);
    sum = t ? ops_.addElems(*sum, *t, false, "add", s) : t;
  }
  return sum ? Value::scalar(*sum) : Value::error();
}

Value Lowerer::lowerCross(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  if (!expectVectorPair(e, fn, args)) return Value::error();
  const Site s = site(e);
  const Value& a = args[0];
  const Value& c = args[1];
  auto term = [&](uint32_t i, uint32_t j) { return ops_.mulElems(a.elems[i], c.elems[j], s); };
  std::vector<Elem> out;
  for (uint32_t i = 0; i < 3; ++i) {
    const uint32_t j = (i + 1) % 3, k = (i + 2) % 3;
    const auto p = term(j, k), m = term(k, j);
    const auto d = p && m ? ops_.addElems(*p, *m, true, "subtract", s) : std::nullopt;
    if (!d) return Value::error();
    out.push_back(*d);
  }
  return Value::vector(std::move(out));
}

// x_of, y_of, z_of: an element of a vector, or the translation of a 4x4 frame.
Value Lowerer::lowerCoordinate(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  const uint32_t k = fn.id == BuiltinId::kXOf ? 0 : fn.id == BuiltinId::kYOf ? 1 : 2;
  const Value& v = args[0];
  if (v.isVector() && v.rows > k) return Value::scalar(v.elems[k]);
  if (v.isMatrix() && v.rows == 4 && v.cols == 4) return Value::scalar(v.elems[k * 4 + 3]);
  error(e.arg(0).range, std::string(fn.name) + " expects a vector of at least " +
                            std::to_string(k + 1) + " or a 4x4 frame, got " + v.shapePhrase());
  return Value::error();
}

Value Lowerer::lowerRotation(const Expr& e, const Builtin&, const std::vector<Value>& args) {
  const Value& m = args[0];
  if (!(m.isMatrix() && m.rows == 4 && m.cols == 4)) {
    error(e.arg(0).range, "rotation expects a 4x4 frame, as frame(q, k), got " + m.shapePhrase());
    return Value::error();
  }
  std::vector<Elem> out;
  for (uint32_t r = 0; r < 3; ++r) {
    for (uint32_t c = 0; c < 3; ++c) out.push_back(m.elems[r * 4 + c]);
  }
  return Value::matrix(3, 3, std::move(out));
}

Value Lowerer::lowerAxis(const Expr& e, const Builtin&, const std::vector<Value>& args) {
  const Value& m = args[0];
  const bool frame = m.isMatrix() && m.rows == 4 && m.cols == 4;
  const bool rot = m.isMatrix() && m.rows == 3 && m.cols == 3;
  if (!frame && !rot) {
    error(e.arg(0).range, "axis expects a 4x4 frame or a 3x3 rotation, got " + m.shapePhrase());
    return Value::error();
  }
  const auto i = constantInteger(args[1], e.arg(1).range, "the axis number");
  if (!i) return Value::error();
  if (*i < 1 || *i > 3) {
    error(e.arg(1).range,
          "axis " + std::to_string(*i) + " does not exist: the axes are 1 (x), 2 (y) and 3 (z)");
    return Value::error();
  }
  const uint32_t col = static_cast<uint32_t>(*i - 1);
  std::vector<Elem> out;
  for (uint32_t r = 0; r < 3; ++r) out.push_back(m.elems[r * m.cols + col]);
  return Value::vector(std::move(out));
}

// angle_between(u, v) = atan2(|u x v|, u . v): defined everywhere, accurate near 0 and 180
// degrees (where acos of the normalised dot product loses half its digits).
Value Lowerer::lowerAngleBetween(const Expr& e, const Builtin& fn, const std::vector<Value>& args) {
  const std::string name = fn.name;
  const Site s = site(e);
  for (std::size_t k = 0; k < 2; ++k) {
    if (!args[k].isVector() || args[k].rows != 3) {
      error(e.arg(k).range, name + " expects two vectors of 3, got " + args[k].shapePhrase());
      return Value::error();
    }
  }
  std::vector<Elem> u = args[0].elems, v = args[1].elems;
  for (std::vector<Elem>* w : {&u, &v}) {
    for (std::size_t i = 1; i < 3; ++i) {
      if (!ops_.unify((*w)[0], (*w)[i], "take the angle between", s)) return Value::error();
    }
    for (Elem& x : *w) {
      if (x.dim == Dim::kAngle) {
        error(e.op_range, name + " expects directions (lengths or plain numbers), not angles");
        return Value::error();
      }
      x = ops_.withDim(x, Dim::kScalar);  // a direction's unit does not change its angle
    }
  }
  auto mul = [&](const Elem& a, const Elem& b) {
    return ops_.binary(Op::kMul, a, b, Dim::kScalar, s);
  };
  auto add = [&](const Elem& a, const Elem& b) {
    return ops_.binary(Op::kAdd, a, b, Dim::kScalar, s);
  };
  auto sub = [&](const Elem& a, const Elem& b) {
    return ops_.binary(Op::kSub, a, b, Dim::kScalar, s);
  };
  Elem dot = add(add(mul(u[0], v[0]), mul(u[1], v[1])), mul(u[2], v[2]));
  Elem cross2;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const Elem c = sub(mul(u[j], v[k]), mul(u[k], v[j]));
    const Elem c2 = ops_.unary(Op::kSqr, c, Dim::kScalar, s);
    cross2 = i == 0 ? c2 : add(cross2, c2);
  }
  const Elem sine = ops_.unary(Op::kSqrt, cross2, Dim::kScalar, s);
  // |atan2|: the same value (sine >= 0), but an interval enclosure across atan2's cut (u and v
  // possibly opposite on a box) is [0, pi] rather than [-pi, pi].
  const Elem angle = ops_.binary(Op::kAtan2, sine, dot, Dim::kAngle, s);
  const Elem result = ops_.unary(Op::kAbs, angle, Dim::kAngle, s);
  bool unit_column = false;
  auto norm2 = [&](const std::vector<Elem>& w) {
    if (env_.unit_columns.count({&dag_, {w[0].node, w[1].node, w[2].node}})) {
      unit_column = true;
      return dag_.constant(1);
    }
    Elem acc = ops_.unary(Op::kSqr, w[0], Dim::kScalar, s);
    for (std::size_t i = 1; i < 3; ++i) acc = add(acc, ops_.unary(Op::kSqr, w[i], Dim::kScalar, s));
    return acc.node;
  };
  const NodeId norm2_u = norm2(u), norm2_v = norm2(v);
  env_.angles[{&dag_, result.node}] = AngleParts{dot.node, norm2_u, norm2_v, unit_column};
  return Value::scalar(result);
}

Value Lowerer::lowerKinematics(const Expr& e, const Builtin&, const std::vector<Value>& args) {
  const RobotModel* robot = env_.joints.robot;
  const std::string name = e.text;
  if (!robot) {
    if (env_.joints.robot_failed) return Value::error();  // the model's errors say why
    error(e.op_range, name +
                          "(...) needs a robot model; add `robot NAME = \"file.yaml\"` "
                          "to the spec");
    return Value::error();
  }
  const auto n = static_cast<uint32_t>(robot->joints.size());
  const Value& qv = args[0];
  if (!qv.isVector() || qv.rows != n) {
    error(e.arg(0).range, name + " expects one angle per robot joint (a vector of " +
                              std::to_string(n) + ", like q), got " + qv.shapePhrase());
    return Value::error();
  }
  std::vector<NodeId> angles;
  for (std::size_t i = 0; i < qv.size(); ++i) {
    const Elem x = qv.elems[i];
    if (x.dim != Dim::kAngle && x.dim != Dim::kFree) {
      error(e.arg(0).range, name + " expects angles, but element " + std::to_string(i + 1) +
                                " is " + dimPhrase(x.dim));
      return Value::error();
    }
    angles.push_back(ops_.withDim(x, Dim::kAngle).node);
  }
  if (e.text == "position") {
    const auto p = lowerPosition(dag_, *robot, angles);
    return Value::vector({{p[0], Dim::kLength}, {p[1], Dim::kLength}, {p[2], Dim::kLength}});
  }
  const auto k = constantInteger(args[1], e.arg(1).range, "the frame number");
  if (!k) return Value::error();
  if (*k < 0 || *k > static_cast<long long>(n)) {
    error(e.arg(1).range, "frame " + std::to_string(*k) +
                              " does not exist: the robot's frames "
                              "are 0 (base) to " +
                              std::to_string(n));
    return Value::error();
  }
  const FrameNodes f = lowerFrame(dag_, *robot, angles, static_cast<int>(*k));
  for (int c = 0; c < 3; ++c) env_.unit_columns.insert({&dag_, {f[c], f[4 + c], f[8 + c]}});
  std::vector<Elem> elems;
  for (int i = 0; i < 16; ++i) {
    const bool translation = i % 4 == 3 && i < 12;
    elems.push_back({f[i], translation ? Dim::kLength : Dim::kScalar});
  }
  return Value::matrix(4, 4, std::move(elems));
}

}  // namespace lc::lang
