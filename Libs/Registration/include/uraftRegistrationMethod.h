#ifndef uraftRegistrationMethod_h
#define uraftRegistrationMethod_h

#include "uraftImageTypes.h"

#include "itkCommand.h"

#include <memory>

namespace uraft
{

/** One deformable registration method of two 2-D frames, as the command-line modules, the motion compensation and
 *  the benchmark use it: created by name from the registry (CreateRegistrationMethod), it keeps what it loads (a
 *  network, a solver) between the frames of a sequence. */
class RegistrationMethod
{
public:
  virtual ~RegistrationMethod() = default;

  /** The field on the fixed grid, in mm: fixed(x) ~ moving(x + u(x)). `moving` may lie on another grid. `initial`
   *  (may be null) is a field to start from, the neighbouring frame's in a sequence; methods that do not warm-start
   *  ignore it. Throws std::runtime_error (or itk::ExceptionObject) when the registration fails. */
  virtual DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                                  const DisplacementFieldType * initial) = 0;

  /** Whether Register uses `initial`. */
  virtual bool WarmStarts() const { return true; }

  /** How many frames of a sequence are best registered at once, each by its own Clone, on `threads` threads: 1 for
   *  a method that spreads one frame over all of them. */
  virtual unsigned int ConcurrentFrames(int /*threads*/) const { return 1; }

  /** An independent copy (its own state over what can be shared, such as a loaded network) that computes on
   *  `threads` threads, for one of several threads registering frames at once. */
  virtual std::unique_ptr<RegistrationMethod> Clone(int threads) const = 0;

  /** Receives itk::ProgressEvent from the registration's ITK filter (the caller, an itk::ProcessObject), for the
   *  methods that run one; null: none. */
  void SetProgressObserver(itk::Command * observer) { m_ProgressObserver = observer; }
  itk::Command * GetProgressObserver() const { return m_ProgressObserver.GetPointer(); }

private:
  itk::Command::Pointer m_ProgressObserver;
};

} // namespace uraft

#endif
