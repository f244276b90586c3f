/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "nearbedCoupling.H"
#include "entryChecks.H"
#include "demScript.H"
#include "particleChecks.H"
#include "fvc.H"
#include "zeroGradientFvPatchFields.H"
#include "OSspecific.H"
#include "messageNumbers.H"
#include "OStringStream.H"
#include "recordSegments.H"
#include "nearbed_exchange.h"

#include <cmath>
#include <sys/statvfs.h>
#include <cstdio>
#include <stdexcept>

namespace
{


// Documented limits of the printed checks (docs/coupling.md, docs/bench_stability.md), shared with
// fix nearbed/drag and Python
using nearbed::exchange::kCellParticleVolumeLimit;
using nearbed::exchange::kCellHeightLimit;

using nearbed::g6;

std::string g6(const Foam::vector& v)
{
    return g6(v.cdata());
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * Static Functions  * * * * * * * * * * * * * //

bool Foam::nearbedCoupling::present(const fvMesh& mesh)
{
    // the file, readable or not: a broken one must stop the run, not make it
    // a fluid-only run
    return isFile(mesh.time().path()/mesh.time().constant()/"couplingProperties")
        || isFile(mesh.time().globalPath()/mesh.time().constant()/"couplingProperties");
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::nearbedCoupling::nearbedCoupling
(
    const fvMesh& mesh,
    const volVectorField& U,
    const volScalarField& p,
    volScalarField& voidfraction,
    volScalarField& Ksl,
    volVectorField& Us,
    volVectorField& fExplicit,
    const surfaceScalarField& phi,
    const fluidDrive& drive,
    const scalar voidfractionMin
)
:
    mesh_(mesh),
    runTime_(mesh.time()),
    U_(U),
    p_(p),
    voidfraction_(voidfraction),
    Ksl_(Ksl),
    Us_(Us),
    fExplicit_(fExplicit),
    phi_(phi),
    voidfractionMin_(voidfractionMin),
    settings_(mesh),
    selfCorrection_(false),
    staticCached_(false),
    nextDeltaT_(mesh.time().deltaTValue()),
    locator_(mesh),
    inputWidth_(0),
    velocityInput_(nullptr),
    voidFractionInput_(nullptr),
    bedElevation_(nullptr),
    weightedFrom_(0),
    demSteps_(0),
    dMax_(0),
    diag_(mesh.time())
{
    exchange_.reset(new particleExchange(mesh_, locator_));
    startDem();

    settings_.readInterval(dem_->timeStep());

    // The drive and the DEM's gravity must agree
    vector g(Zero);
    {
        double gd[3];
        if (dem_->gravity(gd)) g = vector(gd[0], gd[1], gd[2]);
    }
    const vector f = drive.drivingAcceleration();
    const scalar magF = mag(f);
    if (drive.driveKind() == fluidDrive::kind::flowRate)
    {
        // f follows the flow rate, along flowDirection (0 at a first start)
        if (mag(g & drive.flowDirection()) > 1e-9*mag(g))
        {
            FatalErrorInFunction
                << "drive flowRate: the DEM's gravity " << g6(g).c_str()
                << " has a component along the flow direction "
                << g6(drive.flowDirection()).c_str() << ": the flow-rate "
                << "drive is for a level channel" << exit(FatalError);
        }
    }
    else if (magF > 0 && drive.driveKind() == fluidDrive::kind::slope)
    {
        const scalar along = g & (f/magF);
        if (mag(along - magF) > 1e-6*max(mag(g), magF))
        {
            FatalErrorInFunction
                << "drive slope: the DEM's gravity " << g6(g).c_str() << " has "
                << g6(along).c_str() << " m/s^2 along the flow, the fluid's slope "
                << "g S = " << g6(magF).c_str()
                << ": tilt fix gravity of the DEM script to the same slope"
                << exit(FatalError);
        }
    }
    else if (magF > 0 && mag(g & (f/magF)) > 1e-9*mag(g))
    {
        FatalErrorInFunction
            << "drive pressureGradient: the DEM's gravity " << g6(g).c_str()
            << " has a component along the pressure gradient: use drive "
            << "slope for a tilted channel" << exit(FatalError);
    }

    // The static particles (the frozen bottom): exchanged by default, since
    // cached leaves their drag columns in the DEM at zero (a particle held
    // fixed to measure its drag reads them); with the fix's bed estimated
    // from the particles only the DEM has that bed, so they stay exchanged
    const bool bedOfParticles = fix_.bedSource == "particles";
    const word statics
    (
        settings_.dict().getOrDefault<word>("staticParticles", "exchanged")
    );
    if (statics != "exchanged" && statics != "cached")
    {
        FatalIOErrorInFunction(settings_.dict())
            << "entry 'staticParticles': expected exchanged | cached, got "
            << statics << exit(FatalIOError);
    }
    if (statics == "cached" && bedOfParticles)
    {
        FatalIOErrorInFunction(settings_.dict())
            << "entry 'staticParticles' cached: fix " << fix_.id.c_str()
            << " estimates the bed from the particles ('bed particles'), "
            << "which the fluid side cannot evaluate: use staticParticles "
            << "exchanged, or 'bed coupled'" << exit(FatalIOError);
    }
    staticCached_ = statics == "cached";

    voidFraction_ = voidFractionModel::New(settings_.dict(), locator_, exchange_());
    filter_.reset
    (
        new particleFilter
        (
            mesh_,
            vector(settings_.filterWidth, settings_.filterWidth, settings_.filterHeight)
        )
    );
    solid_.reset
    (
        new solidVolume
        (
            mesh_, locator_, voidFraction_(), exchange_(), voidfractionMin_,
            filter_(), settings_.ddtVoidfraction
        )
    );
    selectInputs(g, drive);
    source_ = momentumSourceModel::New(settings_.dict(), Ksl_, Us_, fExplicit_, fix_.rhoFluid);

    // Settings, once
    Info<< nl << "CFD-DEM coupling (constant/couplingProperties)" << nl
        << "    DEM                  " << settings_.demDirectory()/settings_.dict().getOrDefault<fileName>("demScript", "in.liggghts")
        << ", fix " << fix_.id.c_str() << " model " << fix_.model.c_str()
        << ", rho_f " << fix_.rhoFluid << ", nu " << fix_.nu << nl
        << "    steps                dt_f " << runTime_.deltaTValue()
        << " = " << demSteps_ << " DEM steps of " << dem_->timeStep();
    if (settings_.adaptive)
    {
        Info<< ", adaptive: relaxation <= " << settings_.limitRelaxation
            << ", particle Courant <= " << settings_.limitParticleCourant
            << ", fluid Courant <= " << settings_.limitFluidCourant << ", dt_f <= "
            << settings_.maxDeltaT << ", growth <= " << settings_.maxIncrease << " per step";
    }
    Info<< nl
        << "    voidFraction         ";
    voidFraction_->describe(Info);
    Info<< ", min " << voidfractionMin_;
    Info<< ", ddt(voidfraction) " << (settings_.ddtVoidfraction ? "on" : "off") << nl
        << "    filter               ";
    filter_->describe(Info);
    Info<< nl
        << "    interpolation        "
        << settings_.dict().getOrDefault<word>("interpolation", "cellPoint")
        << (selfCorrection_ ? ", less the self-induced velocity (stokeslet)"
                            : ", self-induced velocity kept") << nl
        << "    to the particles    ";
    for (const particleInput& in : inputs_) Info<< ' ' << in.property();
    Info<< (settings_.allInputs ? " (allInputs)" : " (those the fix reads)") << nl;
    if (bedElevation_)
    {
        Info<< "    bedElevation         ";
        bedElevation_->describe(Info);
        Info<< nl;
    }
    Info<< "    momentumSource       " << source_->name() << nl
        << "    gravity (DEM)        " << g << ", drive " << f << nl << endl;

    // The void fraction of the particles as they are; the static ones first,
    // once, and left to the fluid side from now on
    if (staticCached_)
    {
        dem_->leaveStaticToCoupling();
        exchange_->gatherStatic(particles_);
    }
    exchange_->gather(particles_);
    {
        label nStatic = exchange_->nStatic();
        reduce(nStatic, sumOp<label>());
        Info<< "    staticParticles      "
            << (staticCached_ ? "cached: " : "exchanged") ;
        if (staticCached_)
        {
            Info<< nStatic << " kept by the fluid side";
        }
        Info<< nl;
    }
    forAll(particles_.radius, i) dMax_ = max(dMax_, 2*particles_.radius[i]);
    reduce(dMax_, maxOp<scalar>());
    filter_->scale(dMax_);
    depositParticles();
    voidfraction_.oldTime() == voidfraction_;

    // Cell-to-particle volume ratio, once: the mesh and the particles' sizes
    // do not change. With the filter what shares a grain's volume is its
    // kernel (docs/coupling.md: with a filter of 2 D, cells 0.25 D thin
    // converge where without it they do not)
    {
        const scalar vp = constant::mathematical::pi/6*pow3(dMax_);
        scalar ratio = vp > 0 ? gMin(mesh_.V())/vp : GREAT;
        Info<< "    cell/particle volume " << ratio
            << " (smallest cell over largest particle)";
        if (filter_->active())
        {
            ratio = vp > 0 ? filter_->smallestKernelVolume()/vp : GREAT;
            Info<< ", kernel/particle volume " << ratio
                << " (the smallest cell with the filter)";
        }
        if (ratio < kCellParticleVolumeLimit)
        {
            Info<< ": below " << kCellParticleVolumeLimit << endl;
            WarningInFunction
                << (filter_->active() ? "the filter's kernels" : "cells")
                << " smaller than " << kCellParticleVolumeLimit
                << " particle volumes: the void fraction follows the mesh "
                << "more than the packing" << endl;
        }
        Info<< nl;

        // The cells' height along gravity sets how the flow's profile into
        // the bed is resolved, which no filter across the flow makes up for
        const scalar height = tallestCellAlong(g);
        if (dMax_ > 0 && height > 0)
        {
            Info<< "    tallest cell " << height/dMax_
                << " particle diameters along gravity";
            if (height > (1 + 1e-6)*kCellHeightLimit*dMax_)
            {
                Info<< ": above " << kCellHeightLimit << endl;
                WarningInFunction
                    << "cells up to " << nearbed::g6(height/dMax_).c_str()
                    << " particle diameters tall along gravity: the coupled "
                    << "transport rate was shown to converge on cells of at "
                    << "most " << kCellHeightLimit << " particle diameter (docs/coupling.md, "
                    << "\"Measured: the coupled answer against the cells\")"
                    << endl;
            }
            Info<< nl;
        }
        Info<< endl;
    }
    diag_.start();
}


Foam::nearbedCoupling::~nearbedCoupling()
{
    inputs_.clear();
    dem_.clear();
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::scalar Foam::nearbedCoupling::tallestCellAlong(const vector& g) const
{
    scalar tallest = 0;
    if (mag(g) > VSMALL)
    {
        const vector up = g/mag(g);
        const pointField& pts = mesh_.points();
        for (const labelList& cp : mesh_.cellPoints())
        {
            scalar lo = GREAT, hi = -GREAT;
            for (const label p : cp)
            {
                const scalar z = pts[p] & up;
                lo = min(lo, z);
                hi = max(hi, z);
            }
            tallest = max(tallest, hi - lo);
        }
    }
    reduce(tallest, maxOp<scalar>());
    return tallest;
}


void Foam::nearbedCoupling::startDem()
{
    nearbed::liggghtsLink::options opts =
        settings_.demOptions(exchange_->matchingProcessorGrid());
    const fileName dir = opts.directory;
    const dictionary& vars = settings_.dict().subOrEmptyDict("demVariables");
    // What the script left, before LIGGGHTS' init: the demVariables are its
    // index variables, the processor grid the one given, no atom is one no
    // run can start from
    opts.afterScript = [&](const nearbed::liggghtsLink& dem)
    {
        const demScript script(dir, opts.script, dem);
        checkDemVariables(vars, script);
        checkProcessorGrid(dem, opts.processors, script);
        checkParticles(mesh_, dem, exchange_(), script);
    };

    try
    {
        dem_.reset(new nearbed::liggghtsLink(MPI_COMM_WORLD, opts));
        exchange_->attach(dem_());
        fix_ = dem_->dragFix();
    }
    catch (const std::exception& e)
    {
        FatalErrorInFunction
            << "DEM (" << dir/opts.script << "): " << e.what()
            << exit(FatalError);
    }

    if (!fix_.fluidCoupled)
    {
        FatalErrorInFunction
            << "fix " << fix_.id.c_str() << " (nearbed/drag) of the DEM script "
            << "must read the fluid from the coupling: 'fluid coupled'"
            << exit(FatalError);
    }

    const dimensionedScalar nu
    (
        "nu", dimViscosity,
        IOdictionary
        (
            IOobject
            (
                "transportProperties", runTime_.constant(), mesh_,
                IOobject::MUST_READ, IOobject::NO_WRITE, false
            )
        )
    );
    if (mag(nu.value() - fix_.nu) > 1e-9*nu.value())
    {
        FatalErrorInFunction
            << "nu of the fluid (transportProperties) is " << g6(nu.value()).c_str()
            << ", nu of fix " << fix_.id.c_str() << " is " << g6(fix_.nu).c_str()
            << ": they must be equal" << exit(FatalError);
    }

    const scalar dtf = runTime_.deltaTValue();
    const scalar dtd = dem_->timeStep();
    demSteps_ = label(std::round(dtf/dtd));
    if (demSteps_ < 1 || mag(demSteps_*dtd - dtf) > 1e-9*dtf)
    {
        FatalErrorInFunction
            << "The fluid time step " << g6(dtf).c_str() << " (controlDict "
            << "deltaT) is not a whole multiple of the DEM time step "
            << g6(dtd).c_str()
            << " (timestep of the DEM script)" << exit(FatalError);
    }

    const scalar tDem = dem_->time();
    if (mag(tDem - runTime_.value()) > 0.5*dtd)
    {
        FatalErrorInFunction
            << "The DEM is at t = " << g6(tDem).c_str() << ", the fluid at t = "
            << g6(runTime_.value()).c_str() << (opts.resumed ? ": the DEM script did not read "
            "the restart ${nearbed_restart}" : "")
            << exit(FatalError);
    }
}


void Foam::nearbedCoupling::selectInputs
(
    const vector& gravity,
    const fluidDrive& drive
)
{
    const word scheme(settings_.dict().getOrDefault<word>("interpolation", "cellPoint"));
    if (!particleInterpolation::schemes.found(scheme))
    {
        FatalIOErrorInFunction(settings_.dict())
            << "entry 'interpolation': expected cell | cellPoint | shares, got "
            << scheme << exit(FatalIOError);
    }
    interpolation_.reset(new particleInterpolation(mesh_, scheme, solid_->shares()));

    // The particle's own disturbance out of the fluid velocity, on request:
    // an estimate for isolated particles; in a bed, and for the hindered laws
    // (written with the averaged velocity, which holds every particle's
    // disturbance), it does not apply
    const word self(settings_.dict().getOrDefault<word>("selfInducedVelocity", "none"));
    if (self != "none" && self != "stokeslet")
    {
        FatalIOErrorInFunction(settings_.dict())
            << "entry 'selfInducedVelocity': expected none | stokeslet, got "
            << self << exit(FatalIOError);
    }
    if (self == "stokeslet" && fix_.usesVoidFraction)
    {
        FatalIOErrorInFunction(settings_.dict())
            << "entry 'selfInducedVelocity' stokeslet: the model " << fix_.model.c_str()
            << " of fix " << fix_.id.c_str() << " is written with the averaged "
            << "fluid velocity, which holds every particle's disturbance"
            << exit(FatalIOError);
    }
    selfCorrection_ = self == "stokeslet";
    velocityInput_ =
        new fluidVelocity
        (
            U_, voidfraction_, interpolation_(), filter_(), selfCorrection_,
            fix_.rhoFluid*fix_.nu, fix_.nu
        );
    inputs_.append(velocityInput_);
    // What no fix reads is not sent (its property keeps its default, 1 for
    // the void fraction), unless allInputs
    if
    (
        settings_.allInputs || fix_.usesVoidFraction
     || fix_.othersReadVoidFraction
    )
    {
        particleVoidFraction* eps =
            new particleVoidFraction(voidfraction_, interpolation_());
        inputs_.append(eps);
        voidFractionInput_ = eps;
    }
    if (settings_.dict().getOrDefault<Switch>("pressureGradientForce", true))
    {
        inputs_.append
        (
            new pressureGradientForce
            (
                p_, interpolation_(), fix_.rhoFluid, gravity, drive
            )
        );
    }
    else
    {
        WarningInFunction
            << "pressureGradientForce off: the particles feel neither "
            << "buoyancy nor the fluid's pressure gradient" << endl;
    }
    if (fix_.bedCoupled && (settings_.allInputs || fix_.needsBed))
    {
        bedElevationModel* bed =
            bedElevationModel::New(settings_.dict(), voidfraction_, exchange_()).ptr();
        inputs_.append(bed);
        bedElevation_ = bed;
    }
    else if (fix_.bedCoupled && settings_.dict().found("bedElevation"))
    {
        WarningInFunction
            << "entry 'bedElevation': fix " << fix_.id.c_str() << " (model "
            << fix_.model.c_str() << ") reads no bed elevation: not evaluated "
            << "(allInputs yes evaluates and sends it)" << endl;
    }

    handles_.setSize(inputs_.size());
    widths_.setSize(inputs_.size());
    forAll(inputs_, k)
    {
        try
        {
            handles_[k] = dem_->property(inputs_[k].property(), inputs_[k].width());
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
        widths_[k] = inputs_[k].width();
        inputs_[k].setOffset(inputWidth_);
        inputWidth_ += widths_[k];
    }
}


void Foam::nearbedCoupling::staticDrag(const scalarList& values)
{
    const label n = exchange_->nStatic();
    if (!n) return;
    std::vector<double> d(n), z(n), uf(3*n), v(3*n), eps(n), zbed(n), F(3*n), c(n);
    for (label i = 0; i < n; ++i)
    {
        const scalar* row = &values[inputWidth_*i];
        d[i] = 2*particles_.radius[i];
        z[i] = particles_.position[i].z();
        for (int k = 0; k < 3; ++k)
        {
            uf[3*i + k] = row[velocityInput_->offset() + k];
            v[3*i + k] = particles_.velocity[i][k];
        }
        eps[i] = voidFractionInput_ ? row[voidFractionInput_->offset()] : 1;
        zbed[i] = bedElevation_ ? row[bedElevation_->offset()] : 0;
    }
    dem_->dragOf
    (
        n, d.data(), z.data(), uf.data(), v.data(),
        voidFractionInput_ ? eps.data() : nullptr,
        bedElevation_ ? zbed.data() : nullptr,
        F.data(), c.data()
    );
    std::string bad;
    for (label i = 0; i < n; ++i)
    {
        const vector f(F[3*i], F[3*i + 1], F[3*i + 2]);
        if (!std::isfinite(f.x() + f.y() + f.z() + c[i]) && bad.size() < 2000)
        {
            bad += " " + std::to_string(particles_.tag[i]) + " at "
                + g6(particles_.position[i]) + " (u_f " + g6(vector(uf[3*i],
                uf[3*i + 1], uf[3*i + 2])) + ", eps " + g6(eps[i]) + ")";
        }
        particles_.drag[i] = f;
        particles_.dragCoeff[i] = c[i];
    }
    if (!bad.empty())
    {
        FatalErrorInFunction
            << "The drag of static particles (staticParticles cached) is not "
            << "finite: atoms" << bad.c_str() << abort(FatalError);
    }
}


void Foam::nearbedCoupling::depositParticles()
{
    solid_->deposit(particles_);
    diag_.clamped(solid_->limitSolidFraction());
    solid_->filter(diag_.steps() == 0);
    diag_.volumeError(solid_->setVoidFraction(voidfraction_, particles_));
}


void Foam::nearbedCoupling::toParticles()
{
    interpolation_->update(particles_, weightedFrom_);
    weightedFrom_ = exchange_->nStatic();
    label width = 0;
    forAll(inputs_, k)
    {
        inputs_[k].update(particles_);
        width += widths_[k];
    }
    scalarList values(width*particles_.size());
    forAll(particles_.tag, i)
    {
        label offset = width*i;
        forAll(inputs_, k)
        {
            inputs_[k].evaluate(particles_, i, &values[offset]);
            offset += widths_[k];
        }
    }
    staticDrag(values);
    exchange_->scatter(particles_, values, handles_, widths_);

    // The drag coefficients and the velocities read, through the shares,
    // for the drag at each cell's own velocity (evolve)
    if (interpolation_->usesShares())
    {
        List<vector> u(particles_.size());
        forAll(u, i) u[i] = velocityInput_->interpolated(particles_, i);
        solid_->readTotals(particles_.dragCoeff, u);
    }
}


void Foam::nearbedCoupling::printChecks()
{
    couplingDiagnostics::checkState state;
    state.particles = returnReduce(particles_.size(), sumOp<label>());
    state.target = source_->target();
    state.applied = source_->applied();
    state.open = source_->open();
    state.explicitSource = source_->name() == "explicit";
    state.selfCorrection = selfCorrection_;
    state.capped = returnReduce(velocityInput_->capped, sumOp<label>());
    state.aMax = fluidVelocity::aMax;
    velocityInput_->capped = 0;
    diag_.printChecks(state);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::nearbedCoupling::adaptDeltaT(const scalar fluidCourant)
{
    // Each number grows with dt_f: the largest step that keeps them all
    // within their limits, growing by maxIncrease at most, in whole DEM steps
    const scalar dt = runTime_.deltaTValue();
    scalar target = min(settings_.maxDeltaT, settings_.maxIncrease*dt);
    const auto keep = [&](const scalar number, const scalar limit)
    {
        if (number > 0) target = min(target, dt*limit/number);
    };
    keep(diag_.step().relaxation, settings_.limitRelaxation);
    keep(diag_.step().particleCourant, settings_.limitParticleCourant);
    keep(fluidCourant, settings_.limitFluidCourant);
    const scalar dtd = dem_->timeStep();
    label steps = max(label(1), label(std::floor(target/dtd*(1 + 1e-12))));

    // Land on the end time and the write times: no step past them, and the
    // one before no longer than twice the rest, so that neither Time::run()
    // nor the write index (both judge within half a step) stops or writes
    // a step early
    const scalar t = runTime_.value();
    const auto land = [&](const scalar at)
    {
        const label rest = label(std::round((at - t)/dtd));
        if (rest < 1) return;
        if (rest <= steps) steps = rest;
        else if (rest < 2*steps) steps = max(label(1), rest/2);
    };
    land(runTime_.endTime().value());
    if (settings_.writeAtTimes && settings_.writeInterval > 0)
    {
        const scalar t0 = runTime_.startTime().value();
        const scalar k = std::floor((t - t0)/settings_.writeInterval + 1e-9) + 1;
        land(t0 + k*settings_.writeInterval);
    }
    nextDeltaT_ = steps*dtd;
}


void Foam::nearbedCoupling::evolve()
{
    const scalar dt = runTime_.deltaTValue();
    if (settings_.adaptive)
    {
        const label steps = label(std::round(dt/dem_->timeStep()));
        if (steps < 1 || mag(steps*dem_->timeStep() - dt) > 1e-9*dt)
        {
            FatalErrorInFunction
                << "couplingInterval adaptive: the fluid step " << g6(dt).c_str()
                << " is not a whole number of DEM steps: it was changed "
                << "outside the coupling" << exit(FatalError);
        }
        demSteps_ = steps;
    }
    exchange_->resetBytes();

    const scalar t0 = diag_.now();
    dem_->beginInputs();
    toParticles();
    dem_->endInputs();
    const scalar t1 = diag_.now();

    dem_->run(demSteps_);
    // the DEM restart of a write time, before the gather: write_restart
    // moves atoms between ranks and reorders them, and the gather finds
    // them anew; it is renamed into place once the fields are written
    if (writesNow())
    {
        if (Pstream::master()) mkDir(settings_.demRestart(true).path());
        dem_->writeRestart(settings_.demRestart(true));
    }
    const scalar t2 = diag_.now();

    exchange_->gather(particles_);
    const scalar t3 = diag_.now();

    depositParticles();
    // with the shares: each share's drag at its own cell's velocity, as a
    // Darcy term of the cell (momentum kept: the particle read the mean of
    // the same shares)
    source_->set
    (
        solid_->drag(), solid_->dragCoeff(), solid_->volume(), solid_->momentum(),
        U_, dt,
        interpolation_->usesShares() ? solid_->ownCellDrag(U_) : tmp<vectorField>()
    );
    const scalar t4 = diag_.now();

    diag_.times(t1 - t0, t2 - t1, t3 - t2, t4 - t3, exchange_->bytesSent());

    // Relaxation and particle Courant numbers
    scalar relax = 0, courant = 0;
    forAll(particles_.tag, i)
    {
        relax = max(relax, dt*particles_.dragCoeff[i]/particles_.mass[i]);
        courant = max
        (
            courant,
            mag(particles_.velocity[i])*dt/std::cbrt(mesh_.V()[particles_.cell[i]])
        );
    }
    reduce(relax, maxOp<scalar>());
    reduce(courant, maxOp<scalar>());

    // Fluid relaxation number: the fluid of a cell relaxes towards its
    // particles at the rate Ksl/eps of the semi-implicit source (UEqn.H)
    scalar fluidRelax = 0;
    const scalarField& V = mesh_.V();
    forAll(V, c)
    {
        fluidRelax = max
        (
            fluidRelax,
            dt*solid_->dragCoeff()[c]/(fix_.rhoFluid*voidfraction_[c]*V[c])
        );
    }
    reduce(fluidRelax, maxOp<scalar>());
    diag_.numbers(relax, fluidRelax, courant);
}


void Foam::nearbedCoupling::fluidStarts()
{
    diag_.fluidStarts();
}


void Foam::nearbedCoupling::fluidEnds()
{
    diag_.fluidEnds();
}


void Foam::nearbedCoupling::afterFluid()
{
    const scalar dt = runTime_.deltaTValue();
    source_->close(U_, dt);

    const scalarField co
    (
        0.5*fvc::surfaceSum(mag(phi_))().primitiveField()/mesh_.V()*dt
    );
    const scalar fluidCourant = gMax(co);
    if (settings_.adaptive) adaptDeltaT(fluidCourant);

    // Largest and (negated) smallest over the ranks, in one reduction
    const double mine[5] =
    {
        exchange_->exchangeSeconds(), double(exchange_->bytesSent()),
        -double(exchange_->bytesSent()), double(particles_.size()),
        -double(particles_.size())
    };
    double extreme[5];
    MPI_Allreduce(mine, extreme, 5, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    label n = particles_.size();
    reduce(n, sumOp<label>());
    diag_.endStep
    (
        fluidCourant, n, -source_->target(), source_->applied(), source_->open(),
        extreme
    );

    if (writesNow())
    {
        // The particles for ParaView
        const fileName vtk = runTime_.globalPath()/"VTK";
        if (Pstream::master()) mkDir(vtk);
        dem_->output
        (
            "write_dump " + word(dem_->dragFix().group) + " custom/vtk "
          + vtk/("particles_" + runTime_.timeName() + ".vtk")
          + " id type radius x y z vx vy vz f_" + fix_.id + "[1] f_" + fix_.id
          + "[2] f_" + fix_.id + "[3] f_" + fix_.id + "[5] f_" + fix_.id + "[6]"
        );
    }
    if
    (
        (settings_.checkInterval > 0 && diag_.steps() >= settings_.checkInterval)
     || (settings_.checkInterval == 0 && writesNow())
    )
    {
        printChecks();
    }
}

bool Foam::nearbedCoupling::endsRun(const Time& runTime)
{
    // Time::run()'s test, after the time has been advanced
    return
        runTime.value()
     >= runTime.endTime().value() - 0.5*runTime.deltaTValue();
}


bool Foam::nearbedCoupling::writesNow() const
{
    return runTime_.writeTime() || endsRun(runTime_);
}


void Foam::nearbedCoupling::written(const bool fieldsWritten)
{
    if (!writesNow()) return;
    if (!fieldsWritten)
    {
        FatalErrorInFunction
            << "The fields of t = " << runTime_.timeName() << " could not be "
            << "written (is the disk full?): the DEM restart "
            << settings_.demRestart(true).c_str() << " is left unfinished, and a resume starts "
            << "from the write before" << exit(FatalError);
    }
    // LIGGGHTS does not check its writes: a restart written while the disk
    // filled up is cut short, and leaves no space behind it
    struct statvfs disk;
    if
    (
        Pstream::master() && ::statvfs(settings_.demRestart(true).c_str(), &disk) == 0
     && disk.f_bfree == 0
    )
    {
        FatalErrorInFunction
            << "The disk holding " << settings_.demRestart(true).c_str() << " is full: "
            << "the DEM restart of t = " << runTime_.timeName() << " may be cut "
            << "short and is left unfinished; free space and resume from the "
            << "write before" << exit(FatalError);
    }
    // the time is complete: a resume may start from it
    if (Pstream::master() && !mv(settings_.demRestart(true), settings_.demRestart(false)))
    {
        FatalErrorInFunction
            << "Cannot rename the DEM restart " << settings_.demRestart(true) << " to "
            << settings_.demRestart(false) << exit(FatalError);
    }
}


// ************************************************************************* //
