#include "uraftProgressReporter.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <locale>
#include <sstream>

#include <unistd.h>

namespace uraft::cli
{
namespace
{

std::string EscapeXml(std::string_view text)
{
  std::string escaped;
  for (const char c : text)
  {
    switch (c)
    {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

// Numbers in a fixed format whatever the global locale, since hosts parse them.
std::ostringstream NumberStream()
{
  std::ostringstream stream;
  stream.imbue(std::locale::classic());
  return stream;
}

std::string Fraction(double fraction)
{
  std::ostringstream stream = NumberStream();
  stream << std::round(std::clamp(fraction, 0.0, 1.0) * 1000.0) / 1000.0;
  return stream.str();
}

bool IsTerminal(const std::ostream & stream)
{
  if (&stream == &std::cerr || &stream == &std::clog)
  {
    return ::isatty(STDERR_FILENO) != 0;
  }
  if (&stream == &std::cout)
  {
    return ::isatty(STDOUT_FILENO) != 0;
  }
  return false;
}

std::string Duration(double seconds)
{
  const long long total = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  const long long hours = total / 3600;
  const long long minutes = (total / 60) % 60;
  const long long rest = total % 60;
  std::ostringstream stream = NumberStream();
  if (hours > 0)
  {
    stream << hours << ":" << (minutes < 10 ? "0" : "");
  }
  stream << minutes << ":" << (rest < 10 ? "0" : "") << rest;
  return stream.str();
}

constexpr int BarWidth = 20;

} // namespace

ProgressReporter::ProgressReporter(std::string name, std::string comment)
  : ProgressReporter(std::move(name), std::move(comment), std::cout)
{}

ProgressReporter::ProgressReporter(std::string name, std::string comment, std::ostream & stream)
  : m_Name(std::move(name))
  , m_Stream(stream)
  , m_Start(std::chrono::steady_clock::now())
{
  m_Stream << "<filter-start><filter-name>" << EscapeXml(m_Name) << "</filter-name><filter-comment>"
           << EscapeXml(comment) << "</filter-comment></filter-start>" << std::endl;
}

ProgressReporter::~ProgressReporter()
{
  try
  {
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - m_Start;
    std::ostringstream seconds = NumberStream();
    seconds << std::round(elapsed.count() * 1000.0) / 1000.0;
    m_Stream << "<filter-end><filter-name>" << EscapeXml(m_Name) << "</filter-name><filter-time>" << seconds.str()
             << "</filter-time></filter-end>" << std::endl;
  }
  catch (...)
  {
    // A destructor must not throw; a lost end line only affects the host's display.
  }
}

void ProgressReporter::Progress(double fraction)
{
  if (std::isnan(fraction))
  {
    return;
  }
  const int permille = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 1000.0));
  if (permille == m_LastPermille)
  {
    return;
  }
  m_LastPermille = permille;
  m_Stream << "<filter-progress>" << Fraction(fraction) << "</filter-progress>" << std::endl;
}

void ProgressReporter::StageProgress(double fraction)
{
  if (std::isnan(fraction))
  {
    return;
  }
  m_Stream << "<filter-stage-progress>" << Fraction(fraction) << "</filter-stage-progress>" << std::endl;
}

ProgressBar::ProgressBar(std::string label, long long total, std::ostream & stream)
  : m_Label(std::move(label))
  , m_Total(total)
  , m_Stream(stream)
  , m_Start(std::chrono::steady_clock::now())
{}

std::string ProgressBar::Line(long long done, const std::string & status, bool finished) const
{
  std::ostringstream line = NumberStream();
  line << m_Label;
  if (m_Total > 0)
  {
    const double fraction = std::clamp(static_cast<double>(done) / static_cast<double>(m_Total), 0.0, 1.0);
    const int filled = static_cast<int>(fraction * BarWidth);
    line << " [" << std::string(filled, '#') << std::string(BarWidth - filled, '.') << "] " << done << "/"
         << m_Total;
  }
  else
  {
    line << " " << done;
  }
  // The rate counts only the items done since the first update, so a resumed job's earlier items do not count.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_Start).count();
  const long long counted = done - std::max(m_StartDone, 0LL);
  if (counted > 0 && seconds > 0)
  {
    const double rate = static_cast<double>(counted) / seconds;
    line.precision(3);
    if (rate >= 1)
    {
      line << " " << rate << " it/s";
    }
    else
    {
      line << " " << 1.0 / rate << " s/it";
    }
    if (finished)
    {
      line << " in " << Duration(seconds);
    }
    else if (m_Total > 0 && done < m_Total)
    {
      line << " ETA " << Duration(static_cast<double>(m_Total - done) / rate);
    }
  }
  if (!status.empty())
  {
    line << " " << status;
  }
  return line.str();
}

void ProgressBar::Draw(const std::string & line, bool finished)
{
  if (IsTerminal(m_Stream))
  {
    // Return to the line start and clear what a longer previous line left.
    m_Stream << "\r" << line << "\033[K";
    if (finished)
    {
      m_Stream << "\n";
    }
  }
  else
  {
    m_Stream << line << "\n";
  }
  m_Stream.flush();
  m_LastDraw = std::chrono::steady_clock::now();
}

void ProgressBar::Update(long long done, const std::string & status)
{
  const auto now = std::chrono::steady_clock::now();
  if (m_StartDone < 0)
  {
    m_StartDone = done;
    m_Start = now;
  }
  m_Done = done;
  m_Status = status;
  const bool terminal = IsTerminal(m_Stream);
  const auto interval = terminal ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000);
  const bool firstDraw = m_LastDraw == std::chrono::steady_clock::time_point();
  if (firstDraw || now - m_LastDraw >= interval || (terminal && m_Total > 0 && done >= m_Total))
  {
    Draw(Line(done, status, false), false);
  }
}

void ProgressBar::Finish(const std::string & status)
{
  if (m_Finished)
  {
    return;
  }
  m_Finished = true;
  Draw(Line(m_Done, status.empty() ? m_Status : status, true), true);
}

} // namespace uraft::cli
