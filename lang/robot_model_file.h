#pragma once
// What a robot file is, decided from its name and its bytes before a parser sees it. A spec
// can name any file as its robot (`robot r = "/etc/shadow"`), and a parser's messages quote the
// line they point at: a file that is no robot model at all gets one message that says what it
// is not and quotes none of its lines (no location, so no source line is rendered).

#include <string>
#include <string_view>

#include "lang/diagnostics.h"
#include "lang/source_file.h"

namespace lc::lang {

enum class RobotFormat { kYaml, kUrdf };

/// True if `path` ends in ".xacro" (any case): a xacro macro file, which must be expanded to
/// a URDF first.
bool isXacroPath(const std::string& path);

/// Why `text` is not text a robot loader may read, or "" if it is: a NUL byte, a control byte
/// other than tab, line feed and carriage return, bytes that are not UTF-8, or U+FEFF (after the
/// first character), U+FFFE or U+FFFF (on which TinyXML's two readings of the text disagree,
/// lang/urdf_xml_scan.h). Says where (line and column) but not what the text is.
std::string binaryTextProblem(std::string_view text);

/// Reports (one error; returns false) a file `expected` to be of the given format that is no
/// robot model at all: binary bytes, a xacro file (by its name, or by a xmlns:xacro or <xacro:
/// in it: located there), XML given as a robot YAML, or a URDF that does not start with '<'.
/// True if the loader may go on.
bool checkRobotFileKind(const SourceFile& src, RobotFormat expected, DiagnosticEngine& diags);

/// Why the robot file at `path` may not be read under `root` (CompileOptions::robot_root), or
/// "" if it may: it must resolve (symlinks followed, also when it does not exist) to a path
/// inside the folder `root` resolves to. Checked before the file is looked at, so that a
/// refused path tells nothing about what is there.
std::string robotPathOutsideRoot(const std::string& path, const std::string& root);

/// "robot model 'PATH'": how messages that quote nothing name the file.
std::string robotFileName(const SourceFile& src);

}  // namespace lc::lang
