/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleFilter

Description
    The kernel every exchanged quantity goes through: a Gaussian of standard
    deviation filterWidth x D_max along the horizontal axes x and y and
    filterHeight x D_max along z, a length of the physics (the grains), not
    of the cells. Applied as a diffusion for the time T with D_i T =
    sigma_i^2/2 (Sun & Xiao 2015, Int. J. Multiphase Flow 72), in explicit
    sub-steps whose diagonal stays positive (monotone: no new maxima).
    The Gaussian is separable, and so is the diffusion: one axis after the
    other, each through the faces normal to it in sub-steps of its own
    (about half the face visits of all axes at once, whose sub-step the
    sum of the axes' coefficients limits).

    Both ways with the one kernel, once each:
      - what the particles give (solid volume, drag, drag coefficient,
        volume times velocity), as cell totals: face fluxes added on one
        side and taken on the other, none through a wall, so the totals are
        conserved to round-off at walls, periodic and processor faces;
      - what the particles read: the fluid velocity, filtered as a field
        (the adjoint of the filter of the totals: for cell densities s and
        values u, sum_c V (G s) u = sum_c V s (G u)); the void fraction is
        already the filtered solid volume and is read as it is.

    At the bed. A no-slip wall is the velocity's zero: the velocity is
    filtered with the wall's value at the wall (an odd image), so that a
    linear shear profile is kept exactly; the totals see no flux through it
    (an even image). With filterHeight 0 (the default) the kernel does not
    reach along z at all: the shear of the near-bed flow, which the near-bed
    law reads at the particle's height, is not smeared, and the bed surface
    keeps the void-fraction jump of its cells, while the horizontally
    homogeneous flow and bed lose nothing by the horizontal filter.

    Exact for meshes of faces normal to the axes (the channel's blocks): a
    face's coefficient is |S| / delta (n . Sigma n) / 2 with Sigma the
    kernel's covariance, and it belongs to the axis its normal lies along.

SourceFiles
    particleFilter.C

\*---------------------------------------------------------------------------*/

#ifndef particleFilter_H
#define particleFilter_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{

class particleFilter
{
    // Private Data

        const fvMesh& mesh_;

        //- Standard deviations along x, y, z [largest particle diameters]
        const vector widths_;

        //- D_i T per face, |S| delta-coefficient times n . Sigma n / 2, for
        //  the internal and every patch face
        autoPtr<surfaceScalarField> coeff_;

        //- Per axis, the cell pairs of the faces normal to it whose
        //  coefficient is not zero (with filterHeight 0 none along z): the
        //  internal faces and those of the translational cyclic patches
        //  (once, from the owner side), with the coefficient of a sub-step
        labelList pairA_[3], pairB_[3];
        scalarList pairCoeff_[3];

        //- Per axis, the other patches normal to it with a face of
        //  coefficient not zero (walls, processor faces), whose fluxes need
        //  the field's boundary values
        labelList patchFlux_[3];

        //- Per axis, whether any rank has such a coupled patch, or such a
        //  wall (then every rank evaluates the boundary values: a
        //  collective operation)
        bool coupledFlux_[3], wallFlux_[3];

        //- Explicit sub-steps per axis (0: not filtered along it)
        label nSub_[3];

        //- The standard deviations [m], set by scale()
        vector sigma_;

        //- The smallest cell's volume widened by the kernel [m^3], set by
        //  scale()
        scalar smallestKernel_;


    // Private Member Functions

        //- The change of the totals V q over one sub-step along axis d
        //  through the cell pairs
        template<class Type>
        void pairFluxes
        (
            const direction d,
            const Field<Type>& q,
            Field<Type>& change
        ) const;

        //- and through patchFlux_[d] (the walls' with walls: at the field's
        //  values there), from q's boundary values
        template<class Type>
        void patchFluxes
        (
            const direction d,
            const GeometricField<Type, fvPatchField, volMesh>& q,
            const bool walls,
            Field<Type>& change
        ) const;

        //- The axis a face's normal n lies along (the largest component)
        static direction axis(const vector& n);


public:

    //- widths: the standard deviations along x, y, z in largest particle
    //  diameters (zero: no filter along that axis)
    particleFilter(const fvMesh& mesh, const vector& widths);


    // Member Functions

        //- Whether it filters at all
        bool active() const { return cmptMax(widths_) > 0; }

        //- The face coefficients and sub-steps for particles of largest
        //  diameter dMax (once; the mesh does not move)
        void scale(const scalar dMax);

        //- The standard deviations [m]
        const vector& sigma() const { return sigma_; }

        //- The smallest volume a grain's volume is shared over [m^3]: of
        //  all cells, the product over the axes of sqrt(h^2 + 12 sigma^2),
        //  h the cell's width (the box of the cell's and the Gaussian's
        //  variances together); set by scale() where the filter is active
        scalar smallestKernelVolume() const { return smallestKernel_; }
        //- The sub-steps of all axes together
        label nSub() const { return nSub_[0] + nSub_[1] + nSub_[2]; }

        //- Filter cell totals (volume-weighted sums), conservatively: no
        //  flux through walls; along x, then y, then z
        template<class Type>
        void filterTotals(Field<Type>& total) const;

        //- The field filtered (a copy with the field's boundary
        //  conditions); along z, then y, then x: the adjoint of
        //  filterTotals (each axis' diffusion is self-adjoint in the
        //  volume-weighted product, their product's adjoint is the reversed
        //  product). wallValues: the walls at the field's values (an odd
        //  image where they hold zero), else no flux through them as in
        //  filterTotals, which makes it the adjoint at walls too
        template<class Type>
        tmp<GeometricField<Type, fvPatchField, volMesh>> filtered
        (
            const GeometricField<Type, fvPatchField, volMesh>& field,
            const bool wallValues = true
        ) const;

        //- The widths, for the coupling's summary
        void describe(Ostream& os) const;
};

} // End namespace Foam

#ifdef NoRepository
    #include "particleFilterTemplates.C"
#endif

#endif
