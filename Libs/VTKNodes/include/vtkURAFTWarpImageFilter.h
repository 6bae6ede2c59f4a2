/**
 * @class   vtkURAFTWarpImageFilter
 * @brief   Warps an image with a dense displacement field, as itk::WarpImageFilter does.
 *
 * Input port 0 is the image to warp (any scalar type and number of components); input port 1 is the displacement
 * field, a vtkImageData of 2-component (x, y) or 3-component (x, y, z) vectors in physical units (mm), taken from
 * the point data's active vectors, else its active scalars, else its first array. The output lies on the field's
 * grid (extent, spacing, origin and direction) and satisfies
 *
 *     out(x) = in(x + u(x))
 *
 * in physical space: the project's convention and that of itk::WarpImageFilter with the field as output geometry,
 * so that a field registering a frame to a reference warps the frame onto the reference. Points mapped outside the
 * input (beyond half a pixel from its edge) get BackgroundValue.
 *
 * The warp is a vtkGridTransform (the field, expressed along the grid's axes) composed with the linear maps between
 * the field's and the input's index-aligned frames when their direction matrices are not the identity (VTK 9.1's
 * vtkImageReslice ignores direction matrices), resampled by vtkImageReslice.
 */
#ifndef vtkURAFTWarpImageFilter_h
#define vtkURAFTWarpImageFilter_h

#include <vtkImageAlgorithm.h>

class vtkImageData;

class vtkURAFTWarpImageFilter : public vtkImageAlgorithm
{
public:
  static vtkURAFTWarpImageFilter * New();
  vtkTypeMacro(vtkURAFTWarpImageFilter, vtkImageAlgorithm)
  void PrintSelf(ostream & os, vtkIndent indent) override;

  /** The displacement field (input port 1). */
  void SetDisplacementFieldConnection(vtkAlgorithmOutput * output) { this->SetInputConnection(1, output); }
  void SetDisplacementFieldData(vtkDataObject * field) { this->SetInputData(1, field); }

  enum InterpolationModes
  {
    Nearest = 0,
    Linear = 1,
    Cubic = 3
  };
  /** Interpolation of the input image (default Linear, as the project's ITK warps). */
  vtkSetClampMacro(InterpolationMode, int, Nearest, Cubic);
  vtkGetMacro(InterpolationMode, int);
  void SetInterpolationModeToNearest() { this->SetInterpolationMode(Nearest); }
  void SetInterpolationModeToLinear() { this->SetInterpolationMode(Linear); }
  void SetInterpolationModeToCubic() { this->SetInterpolationMode(Cubic); }

  /** Value of output pixels mapped outside the input (default 0). */
  vtkSetMacro(BackgroundValue, double);
  vtkGetMacro(BackgroundValue, double);

protected:
  vtkURAFTWarpImageFilter();
  ~vtkURAFTWarpImageFilter() override = default;

  int FillInputPortInformation(int port, vtkInformation * info) override;
  int RequestInformation(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  int RequestUpdateExtent(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  int RequestData(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;

  int InterpolationMode = Linear;
  double BackgroundValue = 0.0;

private:
  vtkURAFTWarpImageFilter(const vtkURAFTWarpImageFilter &) = delete;
  void operator=(const vtkURAFTWarpImageFilter &) = delete;
};

#endif
