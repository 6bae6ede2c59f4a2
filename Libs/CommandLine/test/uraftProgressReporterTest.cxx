#include "uraftProgressReporter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <sstream>

using uraft::cli::ProgressBar;
using uraft::cli::ProgressReporter;

TEST(CommandLineProgressReporter, WritesTheSlicerProtocol)
{
  std::ostringstream stream;
  {
    ProgressReporter reporter("URAFTRegistration", "Registering frames", stream);
    reporter.Progress(0.25);
    reporter.Progress(0.25); // not repeated
    reporter.Progress(0.2504); // rounds to the same 0.1 %
    reporter.StageProgress(0.5);
    reporter.Progress(1.5); // clamped
  }
  const std::string text = stream.str();
  const std::regex expected("<filter-start><filter-name>URAFTRegistration</filter-name>"
                            "<filter-comment>Registering frames</filter-comment></filter-start>\n"
                            "<filter-progress>0.25</filter-progress>\n"
                            "<filter-stage-progress>0.5</filter-stage-progress>\n"
                            "<filter-progress>1</filter-progress>\n"
                            "<filter-end><filter-name>URAFTRegistration</filter-name>"
                            "<filter-time>[0-9.]+(e-[0-9]+)?</filter-time></filter-end>\n");
  EXPECT_TRUE(std::regex_match(text, expected)) << text;
}

TEST(CommandLineProgressReporter, EscapesXmlCharacters)
{
  std::ostringstream stream;
  {
    ProgressReporter reporter("A<B>", "x & \"y\" 'z'", stream);
  }
  EXPECT_NE(stream.str().find("<filter-name>A&lt;B&gt;</filter-name>"), std::string::npos) << stream.str();
  EXPECT_NE(stream.str().find("<filter-comment>x &amp; &quot;y&quot; &apos;z&apos;</filter-comment>"),
            std::string::npos)
    << stream.str();
}

TEST(CommandLineProgressBar, PrintsPlainLinesWhenNotATerminal)
{
  std::ostringstream stream;
  ProgressBar bar("train", 100, stream);
  bar.Update(0, "loss 0.50");
  bar.Update(42, "loss 0.12"); // within 10 s of the first line: not printed
  bar.Finish();
  const std::string text = stream.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  const std::regex expected("train \\[\\.{20}\\] 0/100 loss 0\\.50\n"
                            "train \\[#{8}\\.{12}\\] 42/100 [0-9.e+]+ (it/s|s/it) in 0:00 loss 0\\.12\n");
  EXPECT_TRUE(std::regex_match(text, expected)) << text;
}

TEST(CommandLineProgressBar, NoRateBeforeAnythingIsCounted)
{
  std::ostringstream stream;
  ProgressBar bar("frames", 10, stream);
  bar.Update(0);
  bar.Finish("done");
  EXPECT_NE(stream.str().find("frames [....................] 0/10"), std::string::npos) << stream.str();
  EXPECT_NE(stream.str().find("0/10 done"), std::string::npos) << stream.str(); // nothing counted, no rate
}

TEST(CommandLineProgressBar, UnknownTotalShowsCount)
{
  std::ostringstream stream;
  ProgressBar bar("reading", 0, stream);
  bar.Update(5);
  bar.Finish();
  EXPECT_EQ(stream.str().substr(0, 10), "reading 5\n") << stream.str();
}

TEST(CommandLineProgressBar, FinishPrintsOnce)
{
  std::ostringstream stream;
  ProgressBar bar("x", 2, stream);
  bar.Update(2);
  bar.Finish();
  bar.Finish();
  const std::string text = stream.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
}
