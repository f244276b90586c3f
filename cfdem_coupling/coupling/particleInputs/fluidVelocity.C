/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "fluidVelocity.H"
#include "mathematicalConstants.H"

// * * * * * * * * * * * * * * * * Members * * * * * * * * * * * * * * * * * //

Foam::fluidVelocity::fluidVelocity
(
    const volVectorField& U,
    const volScalarField& voidfraction,
    const particleInterpolation& interp,
    const particleFilter& filter,
    const bool selfCorrection,
    const scalar mu,
    const scalar nu
)
:
    U_(U),
    voidfraction_(voidfraction),
    interp_(interp),
    filter_(filter),
    floor_(U.mesh().bounds().min().z()),
    selfCorrection_(selfCorrection),
    mu_(mu),
    nu_(nu),
    capped(0)
{}


Foam::vector Foam::fluidVelocity::selfShare
(
    const coupledParticles& particles,
    const label i,
    const vector& U
) const
{
    using constant::mathematical::pi;
    const scalar h2 = sqr(std::cbrt(U_.mesh().V()[particles.cell[i]]));
    const scalar own = h2/12 + h2/6 + sqr(particles.radius[i])/5;
    const scalar b = particles.dragCoeff[i];
    if (!filter_.active())
    {
        const scalar a = b*std::sqrt(2/pi)/(6*pi*mu_*std::sqrt(own));
        return vector(a, a, a);
    }
    const scalar chi = selfDisturbance::handOver
    (
        interp_.interpolate(voidfraction_, supportVoidFraction_, particles, i)
    );
    if (chi <= 0) return Zero;
    const vector& sigma = filter_.sigma();
    const scalar sh = std::sqrt(own + 2*sqr(sigma.x()));
    const Pair<scalar> c =
        selfDisturbance::gaussian(sh, std::sqrt(own + 2*sqr(sigma.z())));
    const scalar h = max(particles.position[i].z() - floor_, particles.radius[i]);
    const Pair<scalar> image = selfDisturbance::wallImage(sh, h);
    const scalar Re = mag(U - particles.velocity[i])*sh/nu_;
    const scalar k = b*selfDisturbance::oseen(Re)*chi/mu_;
    return vector
    (
        k*(c.first() + image.first()), k*(c.first() + image.first()),
        k*(c.second() + image.second())
    );
}


void Foam::fluidVelocity::update(const coupledParticles&)
{
    if (filter_.active())
    {
        // read with the shares, the exact adjoint of the totals' filter
        // (no flux through walls): then u_p = sum_c W_pc U_c
        filteredU_ = filter_.filtered(U_, !interp_.usesShares());
        supportU_ = interp_.support(filteredU_());
        if (selfCorrection_)
        {
            supportVoidFraction_ = interp_.support(voidfraction_);
        }
    }
    else
    {
        supportU_ = interp_.support(U_);
    }
}


Foam::vector Foam::fluidVelocity::interpolated
(
    const coupledParticles& particles,
    const label i
) const
{
    const volVectorField& U = filter_.active() ? filteredU_() : U_;
    return interp_.interpolate(U, supportU_, particles, i);
}


void Foam::fluidVelocity::evaluate
(
    const coupledParticles& particles,
    const label i,
    scalar* value
) const
{
    vector u = interpolated(particles, i);
    if (selfCorrection_)
    {
        vector a = selfShare(particles, i, u);
        if (cmptMax(a) > aMax)
        {
            a = min(a, vector(aMax, aMax, aMax));
            ++capped;
        }
        const vector& v = particles.velocity[i];
        for (direction d = 0; d < vector::nComponents; ++d)
        {
            u[d] = (u[d] - a[d]*v[d])/(1 - a[d]);
        }
    }
    value[0] = u.x(); value[1] = u.y(); value[2] = u.z();
}


// ************************************************************************* //
