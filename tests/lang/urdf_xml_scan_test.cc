// The URDF's structure scan (lang/urdf_xml_scan.h): its depth is never below TinyXML's own
// (checked on tricky texts against the tree TinyXML builds), and deep files are refused with a
// located error instead of overflowing TinyXML's recursive parser.
#include "lang/urdf_xml_scan.h"

#include <gtest/gtest.h>
#include <tinyxml.h>

#include <algorithm>
#include <string>
#include <vector>

#include "lang/urdf_model.h"

namespace lc::lang {
namespace {

int treeDepth(const TiXmlNode* n) {
  int deepest = 0;
  for (const TiXmlElement* e = n->FirstChildElement(); e; e = e->NextSiblingElement()) {
    deepest = std::max(deepest, 1 + treeDepth(e));
  }
  return deepest;
}

int tinyXmlDepth(const std::string& text) {
  TiXmlDocument doc;
  const std::string padded = text + std::string(8, '\0');
  doc.Parse(padded.c_str(), nullptr, TIXML_ENCODING_UTF8);
  return treeDepth(&doc);  // what it built, also when it then stopped with an error
}

TEST(UrdfXmlScan, NeverShallowerThanTinyXml) {
  const std::vector<std::string> texts = {
      "<robot><a><b/></a></robot>",
      "<robot><a x='>' y=\"/>\"><b><c/></b></a></robot>",
      "<robot><!-- <a><b><c> --><a><b/></a></robot>",
      "<robot><![CDATA[ <a><b><c> ]]><a><b/></a></robot>",
      "<?xml version='>  <!--'?><robot><a><b><c/></b></a></robot> -->",
      "<?xml foo='>' ?><robot><a><b/></a></robot>",
      "<?pi <!-- ?><robot><a><b/></a></robot> -->",
      "<robot><! <!-- ><a><b/></a></robot> -->",
      "<robot><a x=1 y=2><b z=3/></a></robot>",
      "<robot><a x=1'><b/></a></robot>",
      "<robot>text > more <a>&#x3c;<b>&amp;</b></a></robot>",
      "<robot><a\tx\n=\n'1'\r><b/></a></robot>",
      "<robot><a></b><c><d/></c></robot>",
      "</x><robot><a><b/></a></robot>",
      "<robot><_a><\xC3\xA9><b/></\xC3\xA9></_a></robot>",
      "<robot>< a><b><c/></b></robot>",
      "\xEF\xBB\xBF<robot><a><b/></a></robot>",
      "<robot><a x='<!--'><b><c/></b></a> --></robot>",
      "<robot><a/ ><b><c/></b></robot>",
  };
  for (const std::string& t : texts) {
    const XmlScanResult scan = scanXmlStructure(t, 1000);
    EXPECT_EQ(scan.problem, XmlScanResult::Problem::kNone) << t;
    EXPECT_GE(scan.max_depth, tinyXmlDepth(t)) << t;
  }
}

std::string nested(int n) {
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <gazebo>\n";
  for (int i = 0; i < n; ++i) s += "<g>";
  for (int i = 0; i < n; ++i) s += "</g>";
  return s + "\n  </gazebo>\n</robot>\n";
}

TEST(UrdfXmlScan, FindsTheElementThatCrossesTheBound) {
  const std::string text = nested(300);
  const XmlScanResult scan = scanXmlStructure(text, 256);
  ASSERT_EQ(scan.problem, XmlScanResult::Problem::kTooDeep);
  // <robot> is depth 1, <gazebo> 2, the 255th <g> is 257.
  EXPECT_EQ(scan.offset, text.find("<g>") + 254 * 3);
  EXPECT_EQ(scanXmlStructure(nested(254), 256).problem, XmlScanResult::Problem::kNone);
}

TEST(UrdfXmlScan, DoctypeIsFound) {
  const std::string text = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [ <!ENTITY a \"1\"> ]>\n<robot/>";
  const XmlScanResult scan = scanXmlStructure(text);
  EXPECT_EQ(scan.problem, XmlScanResult::Problem::kDoctype);
  EXPECT_EQ(scan.offset, text.find("<!DOCTYPE"));
}

TEST(UrdfXmlScan, FiftyThousandNestedElementsAreRefusedNotACrash) {
  DiagnosticEngine diags;
  RobotModel m;
  const SourceFile src("deep.urdf", nested(50000));
  EXPECT_FALSE(loadUrdfModelText(src, {}, diags, &m));
  const std::string out = renderAll(diags);
  EXPECT_NE(out.find("deep.urdf:4:763: error: elements nest deeper than 256 levels here"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace lc::lang
