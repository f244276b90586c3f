// Stop on a value of the fields the coupling sets (voidfraction, Ksl, Us,
// fExplicit) that the equations cannot take, naming the field, the first
// offending cell or patch face and the time.  Run at start-up and at the
// start of every time step.  Checked, never clipped; the void fraction's
// bounds to round-off (the coupling's solid-fraction limit fills a cell to
// exactly 1 - voidfractionMin, which 1 - V_s/V leaves a unit below).
{
    checkBounded
    (
        voidfraction, voidfractionMin - SMALL, 1 + SMALL,
        "[voidfractionMin, 1] = [" + Foam::name(voidfractionMin) + ", 1]"
    );
    checkFinite(Ksl);
    checkFieldValues(Ksl, [](const scalar v) { return v >= 0; }, "negative");
    checkFinite(Us);
    checkFinite(fExplicit);
}
