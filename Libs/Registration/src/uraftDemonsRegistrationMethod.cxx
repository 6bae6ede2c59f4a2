#include "uraftRegistrationMethodFactories.h"

namespace uraft
{
namespace
{

/** RegisterWithDemons: spreads each frame over ITK's global default number of threads. */
class DemonsMethod : public RegistrationMethod
{
public:
  explicit DemonsMethod(const DemonsParameters & parameters)
    : m_Parameters(parameters)
  {}

  DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType * initial) override
  {
    DemonsParameters parameters = m_Parameters;
    parameters.initialField = initial;
    return RegisterWithDemons(fixed, moving, parameters, GetProgressObserver());
  }

  std::unique_ptr<RegistrationMethod> Clone(int) const override
  {
    auto copy = std::make_unique<DemonsMethod>(m_Parameters);
    copy->SetProgressObserver(GetProgressObserver());
    return copy;
  }

private:
  DemonsParameters m_Parameters;
};

} // namespace

std::unique_ptr<RegistrationMethod>
CreateDemonsMethod(const DemonsParameters & parameters)
{
  return std::make_unique<DemonsMethod>(parameters);
}

} // namespace uraft
