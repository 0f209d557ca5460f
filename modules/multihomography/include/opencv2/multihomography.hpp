// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The public API: cv::refineHomographies, cv::findMultipleHomographies, their parameters,
// reports and constants, with the math of Chen & Suter 2009 in the doxygen.

#ifndef OPENCV_MULTIHOMOGRAPHY_HPP
#define OPENCV_MULTIHOMOGRAPHY_HPP

#include <opencv2/core.hpp>
#include "opencv2/multihomography/synthetic.hpp"

/**
@defgroup multihomography Joint refinement of the homographies of several planes over two views

Several planes seen in the same two views share one camera motion. In the canonical form of
@cite ChenSuter2009, with the first camera \f$P = [I|0]\f$ and the second \f$P' = [R|t]\f$
(\f$R\f$ a general invertible matrix in the uncalibrated case), the plane
\f$\pi_i = (-v_i^T, 1)^T\f$ induces the homography

\f[ \mathcal{H}_i \sim R + t\, v_i^T , \qquad x' \sim \mathcal{H}_i\, x . \f]

Stacking the row-major vectorizations \f$h_i = vec(\mathcal{H}_i^T)\f$ as the columns of the
\f$9 \times n\f$ matrix \f$\mathbf{H}\f$ gives \f$\mathbf{H} = u\, d^T + f^{-1}(t\, v^T)\f$:
a rank-one part \f$u d^T\f$ (\f$u \propto vec(R^T)\f$, \f$d\f$ the unknown per-plane scales)
plus a part that, rearranged by \f$f\f$ into a \f$3 \times 3n\f$ matrix, is the rank-one
\f$t\,[v_1^T \dots v_n^T]\f$. The homographies therefore lie in the 4-dimensional subspace
\f$[u, U_t]\f$, \f$U_t = t \otimes I_3\f$, which can be estimated from as few as three planes
(or two, through the epipole). The joint estimator minimizes the covariance-weighted objective

\f[ \| \mathbf{H} - u\, d^T - f^{-1}(t\, v^T) \|_{C} \tag{8} \f]

over \f$u, d, t, v\f$, where \f$\mathbf{H}\f$ holds the normalized DLT homographies and
\f$C\f$ their first-order covariances, and then re-estimates each homography by a DLT
constrained to the subspace.

@{
*/

namespace cv {

//! Estimators of cv::refineHomographies.
enum RefineHomographiesMethod
{
    //! Independent normalized DLT of every plane (each plane normalized on its own, as
    //! findHomography with method 0 does): the baseline of @cite ChenSuter2009.
    REFINE_HOMOGRAPHIES_DLT = 0,
    //! Naive rank-4 projection of the DLT homographies by an SVD @cite ShashuaAvidan1996;
    //! needs at least 5 planes.
    REFINE_HOMOGRAPHIES_RANK4 = 1,
    //! The joint estimator of @cite ChenSuter2009 (Sect. 4.2): covariance-weighted rank-one
    //! decomposition, then a subspace-constrained DLT per plane, then (ours) two Gauss-Newton
    //! passes of (18) in the same parametrization. The default.
    REFINE_HOMOGRAPHIES_SUBSPACE = 2,
    //! Bundle adjustment over the motion (Sect. 5 of @cite ChenSuter2009): minimizes the
    //! symmetric transfer error (18) (or (17), see RefineHomographiesParams::bundleObjective)
    //! over \f$A, t, v_i\f$ with \f$\mathcal{H}_i \sim A + t v_i^T\f$, started from the SUBSPACE
    //! estimate unless RefineHomographiesParams::refinementStart says otherwise; the pipeline the
    //! paper recommends.
    REFINE_HOMOGRAPHIES_BUNDLE = 3,
    //! Joint maximum-likelihood (Gold Standard) refinement, beyond the paper: minimizes the
    //! reprojection error \f$\sum_i \sum_j (d(x_j, y_j)^2 + d(x'_j, \mathcal{H}_i y_j)^2) /
    //! \hat\sigma_i^2\f$ over \f$A, t, v_i\f$ and one corrected point \f$y_j\f$ per correspondence
    //! @cite HartleyZisserman2003 (Sect. 4.5), so that every plane's corrected points obey one
    //! shared motion (3n + 7 motion unknowns; \f$\hat\sigma_i\f$ is
    //! RefineHomographiesReport::sigmas).
    //! Started from the BUNDLE (18) solution. Where some plane is
    //! REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED, returns that BUNDLE solution: the Gold Standard
    //! would move such a plane's homography arbitrarily far along its flat direction.
    REFINE_HOMOGRAPHIES_ML = 4
};

//! Objectives of the BUNDLE method; the values are the paper's suffixes (BA-...-0, BA-...-1).
enum RefineHomographiesBundleObjective
{
    //! Objective (18): each plane's symmetric transfer error divided by \f$\sigma_i^2\f$,
    //! \f$\sigma_i\f$ estimated from the plane's DLT residuals and held fixed (the default).
    REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED = 0,
    //! Objective (17): the plain sum of the symmetric transfer errors; favours the noisiest plane.
    REFINE_HOMOGRAPHIES_TRANSFER = 1
};

//! Where the BUNDLE and ML refinements start.
enum RefineHomographiesStart
{
    //! From the SUBSPACE estimate (the paper's BA-pro; the default). With objective (18), when
    //! the lowest objective reached is improbably high for the model (above the separate DLTs'
    //! by more than the 0.9 quantile of \f$\chi^2_{5n-7}\f$), the starts of
    //! REFINE_HOMOGRAPHIES_START_DLT are refined as well and the lowest objective wins.
    REFINE_HOMOGRAPHIES_START_SUBSPACE = 0,
    //! From the independent normalized DLT homographies (BA-DLT): the motion closest to them
    //! for t from their \f$M\f$ and for t the epipole, both refined, the lower objective kept.
    REFINE_HOMOGRAPHIES_START_DLT = 1,
    //! From the caller's `initialHomographies` (the report overload of refineHomographies; e.g.
    //! RANSAC results or, in experiments, the ground truth: BA-GT).
    REFINE_HOMOGRAPHIES_START_INITIAL = 2
};

//! Initial translations tried by the SUBSPACE estimator (bit flags).
enum RefineHomographiesInitialization
{
    //! \f$t\f$ from the homographies: null space of \f$M\f$ (Appendix A), then the left null
    //! vector of \f$S\f$ (5); needs \f$n \ge 3\f$.
    REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES = 1,
    //! \f$t\f$ as the epipole in the second view: the left null vector of the fundamental
    //! matrix estimated from all points by the normalized 8-point algorithm.
    REFINE_HOMOGRAPHIES_INIT_EPIPOLE = 2,
    //! Run both and keep the result with the lower objective (8) (the default, with
    //! REFINE_HOMOGRAPHIES_INIT_SPREAD).
    REFINE_HOMOGRAPHIES_INIT_BOTH = 3,
    //! \f$t\f$ from the caller's `initialHomographies` (the null space of their \f$M\f$; for
    //! \f$n = 2\f$ the fixed point of their homology \f$H_2 H_1^{-1}\f$). Meant for studies
    //! with the ground truth (Sect. 5.1.3 of @cite ChenSuter2009: the minimum of (8) reached
    //! from the true \f$t\f$ stands for the global one); combined with the other bits, the
    //! lowest objective (8) wins.
    REFINE_HOMOGRAPHIES_INIT_INITIAL = 4,
    //! Added to the others (on by default): when the lowest objective (8) they reach is above
    //! the 0.9 quantile of \f$\chi^2_{5n-7}\f$ (improbable at the global minimum), 3 more starts
    //! with \f$t\f$ spread over the sphere; a lower objective wins. Both starts above can fall in
    //! the basin of a poor minimum, e.g. with nearly lateral motion.
    REFINE_HOMOGRAPHIES_INIT_SPREAD = 8
};

//! Solvers of objective (8).
enum RefineHomographiesSolver
{
    //! Joint Levenberg-Marquardt over \f$(u, d, t, v)\f$ with the gauge fixed (the default).
    REFINE_HOMOGRAPHIES_SOLVER_LM = 0,
    //! The paper's Core algorithm: the alternation \f$t \to v \to u \to d\f$ of (9).
    REFINE_HOMOGRAPHIES_SOLVER_ALTERNATION = 1
};

//! What the estimator found out about the geometry (bit flags of RefineHomographiesReport::status).
enum RefineHomographiesStatus
{
    REFINE_HOMOGRAPHIES_OK = 0,
    //! All planes are explained by one homography within the noise (pure rotation, or all
    //! points on one plane), against separate homographies and against the shared motion that
    //! SUBSPACE finds: \f$t\f$ is undefined. Every plane receives the joint homography
    //! estimated from all points (BUNDLE and ML start their refinement from it instead, and
    //! clear the flag).
    REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY = 1,
    //! The translation from the homographies was ill-conditioned (e.g. nearly parallel planes):
    //! the rank-3 structure of \f$M\f$ was not found. That start still competes with the
    //! epipole's (when REFINE_HOMOGRAPHIES_INIT_EPIPOLE is set); the lower objective (8) wins.
    REFINE_HOMOGRAPHIES_ILL_CONDITIONED_M = 2,
    //! The fundamental matrix could not be estimated (fewer than 8 points, or degenerate).
    REFINE_HOMOGRAPHIES_NO_EPIPOLE = 4,
    //! The solver of (8) stopped at criteria.maxCount before meeting criteria.epsilon.
    REFINE_HOMOGRAPHIES_MAX_ITERATIONS = 8,
    //! Some planes fitted the joint subspace much worse than their noise allows (see
    //! RefineHomographiesReport::planeConsistency above the 0.999 quantile of chi^2_5); their
    //! covariances were inflated by the excess and (8) solved again.
    REFINE_HOMOGRAPHIES_PLANES_REWEIGHTED = 16,
    //! After the reweighting, some plane still fitted the subspace far worse than its noise
    //! and the motion's error allow (planeConsistency above the 0.999 quantile of chi^2_5 and
    //! of its first-order distribution, an F with nu = 2p - 8 denominator degrees of freedom for
    //! p points), or the motion found from the other planes predicts it worse than its DLT
    //! (doc/method.md, step 8), or its constrained homography was singular: that plane received
    //! its own normalized DLT homography (not raised by BUNDLE and ML, which refine every plane).
    REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE = 32,
    //! The BUNDLE or ML refinement stopped at refinementCriteria.maxCount before meeting
    //! refinementCriteria.epsilon, or could not evaluate its start (a point mapped to infinity;
    //! the start is then returned).
    REFINE_HOMOGRAPHIES_REFINEMENT_NOT_CONVERGED = 64,
    //! The model test rejected one shared motion for all planes: the p-value of
    //! RefineHomographiesReport::modelTest is below RefineHomographiesParams::modelSignificance.
    //! The data (lens distortion, non-planar or mislabelled points, independently moving planes)
    //! do not support the joint estimate, which may then predict new points worse than the
    //! independent DLT.
    REFINE_HOMOGRAPHIES_MODEL_REJECTED = 128,
    //! The model was rejected and RefineHomographiesParams::independentIfRejected was set: every
    //! plane received its own normalized DLT homography (and covariance), as with
    //! REFINE_HOMOGRAPHIES_DLT; the rest of the report still describes the rejected joint fit.
    REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED = 256,
    //! Some plane's points lie on a line in one view up to the noise: their spread across that
    //! line (the smaller principal deviation) is below 3 \f$\hat\sigma_i\f$ (e.g. a plane
    //! seen edge-on, through a camera centre). Its homography is not determined by the data:
    //! whatever the method returned for it fits the noise and should not be trusted. Set by
    //! every method.
    REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED = 512
};

/** @brief Parameters of cv::refineHomographies.

@sa refineHomographies
*/
struct CV_EXPORTS_W_SIMPLE RefineHomographiesParams
{
    CV_WRAP RefineHomographiesParams();

    //! One of cv::RefineHomographiesMethod; REFINE_HOMOGRAPHIES_SUBSPACE by default.
    CV_PROP_RW int method;
    //! Termination of the solver of (8): stop when the absolute change of the objective is below
    //! criteria.epsilon (1e-10, as in @cite ChenSuter2009) or after criteria.maxCount
    //! iterations (10000; the alternation may need thousands, the LM solver a few dozen).
    CV_PROP_RW TermCriteria criteria;
    //! Weight (8) by the first-order covariances of the DLT homographies (true, the default) or
    //! use the plain Frobenius norm of the unit-norm homographies (false).
    CV_PROP_RW bool weighted;
    //! Bit set of cv::RefineHomographiesInitialization; REFINE_HOMOGRAPHIES_INIT_BOTH |
    //! REFINE_HOMOGRAPHIES_INIT_SPREAD by default.
    CV_PROP_RW int initialization;
    //! One of cv::RefineHomographiesSolver; REFINE_HOMOGRAPHIES_SOLVER_LM by default.
    CV_PROP_RW int solver;
    //! Symmetric transfer error (pixels) below which a point is an inlier of the initial
    //! homography of its plane; used only when initial homographies are given without masks.
    //! 3 by default.
    CV_PROP_RW double inlierThreshold;
    //! Objective of the BUNDLE method, a cv::RefineHomographiesBundleObjective;
    //! REFINE_HOMOGRAPHIES_TRANSFER_WEIGHTED (18) by default.
    CV_PROP_RW int bundleObjective;
    //! Start of the BUNDLE and ML refinements, a cv::RefineHomographiesStart;
    //! REFINE_HOMOGRAPHIES_START_SUBSPACE by default.
    CV_PROP_RW int refinementStart;
    //! Termination of the BUNDLE and ML refinements (Levenberg-Marquardt): stop when an accepted
    //! step changes the objective by less than epsilon in absolute value (1e-10, as the paper)
    //! or after maxCount iterations (500).
    CV_PROP_RW TermCriteria refinementCriteria;
    //! Optional 3x3 camera matrices \f$K, K'\f$ of the two views (both or neither). When given,
    //! BUNDLE and ML refine a calibrated motion, \f$\mathcal{H}_i \sim K'(R + t v_i^T)K^{-1}\f$
    //! with \f$R\f$ a rotation (3n + 5 unknowns), and the report gives \f$R\f$ and \f$t\f$.
    //! Other methods ignore them.
    CV_PROP_RW Mat cameraMatrix1;
    CV_PROP_RW Mat cameraMatrix2;
    //! Significance level of the model test (see RefineHomographiesReport::modelTest): below it
    //! the status gets REFINE_HOMOGRAPHIES_MODEL_REJECTED. 0.001 by default; 0 never rejects.
    CV_PROP_RW double modelSignificance;
    //! When the model test rejects the shared motion, return the independent normalized DLT
    //! homographies instead of the joint ones (REFINE_HOMOGRAPHIES_INDEPENDENT_RETURNED).
    //! false by default.
    CV_PROP_RW bool independentIfRejected;
    //! Also return the joint covariance of all the homographies,
    //! RefineHomographiesReport::jointCovariance (9n x 9n). false by default.
    CV_PROP_RW bool jointCovariance;
};

/** @brief What cv::refineHomographies found, besides the homographies.

All quantities are in pixel coordinates (x right, y down) of the input, except
the subspace basis, which lives in the jointly normalized coordinates in which the estimator works
(see `normalization`).
*/
struct CV_EXPORTS_W_SIMPLE RefineHomographiesReport
{
    CV_WRAP RefineHomographiesReport();

    //! Translation / epipole in the second view, 3x1 CV_64F, unit norm, up to sign (its largest
    //! entry made positive); empty for the DLT and RANK4 methods and when the status has
    //! REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY.
    CV_PROP_RW Mat t;
    //! Orthonormal 9x4 CV_64F basis of the homography subspace \f$[u, U_t]\f$ in normalized
    //! coordinates (rank-4 basis for RANK4; \f$[A, t \otimes I_3]\f$ of the refined motion for
    //! BUNDLE and ML; empty for DLT).
    CV_PROP_RW Mat subspace;
    //! The 3x3 CV_64F normalizations (T of view 1, then T' of view 2) in which `subspace` lives:
    //! \f$\tilde{\mathcal{H}} = T' \mathcal{H} T^{-1}\f$.
    CV_PROP_RW std::vector<Mat> normalization;
    //! Objective (8) at the solution, covariance-weighted (about chi-square with \f$5n - 7\f$
    //! degrees of freedom when the model holds, but computed with the inflated covariances when
    //! planes were reweighted: test the model with `modelTest` instead); 0 for DLT and RANK4.
    //! This and the next four fields come from the last reweighting round.
    CV_PROP_RW double objective;
    //! Iterations of the solver of (8) for the winning initialization.
    CV_PROP_RW int iterations;
    //! The initialization that won: REFINE_HOMOGRAPHIES_INIT_HOMOGRAPHIES,
    //! REFINE_HOMOGRAPHIES_INIT_EPIPOLE, REFINE_HOMOGRAPHIES_INIT_INITIAL or
    //! REFINE_HOMOGRAPHIES_INIT_SPREAD; 0 when none ran.
    CV_PROP_RW int initialization;
    //! Objective (8) reached from each initialization (-1 when that one did not run).
    CV_PROP_RW double objectiveFromHomographies;
    CV_PROP_RW double objectiveFromEpipole;
    CV_PROP_RW double objectiveFromInitial;
    //! Per-plane noise estimate \f$\hat\sigma_i\f$ (pixels): the square root of the plane's
    //! minimal Sampson error (Gauss-Newton steps from its DLT) over \f$2 p_i - 8\f$
    //! degrees of freedom; planes with exactly 4 points get the pooled estimate of the others.
    CV_PROP_RW std::vector<double> sigmas;
    //! Per-plane 9x9 CV_64F first-order covariance of the returned homography (row-major
    //! vectorization, scaled as returned: h33 = 1, so of rank 8 with no h33 row or column), at
    //! the noise levels `sigmas`. DLT: each plane's own (Appendix D). SUBSPACE, BUNDLE and ML:
    //! the inverse of the information of all planes' points about the shared motion and the
    //! planes (the Gold Standard's, to first order), evaluated at the returned homographies, so
    //! it includes the uncertainty of the motion; a plane that does not share the motion
    //! (INCONSISTENT_PLANE) has its DLT's. RANK4: the DLTs' carried through the projection, the
    //! uncertainty of the projection included. With SINGLE_HOMOGRAPHY, the joint DLT's.
    //! @note First-order: it describes the error only while the motion is well determined.
    //! When the translation is uncertain by more than a few degrees (nearly parallel planes,
    //! strong noise) the error is larger and less Gaussian than it says (doc/method.md,
    //! "Covariances").
    CV_PROP_RW std::vector<Mat> covariances;
    //! With RefineHomographiesParams::jointCovariance, the 9n x 9n CV_64F first-order
    //! covariance of all the returned homographies stacked (plane by plane, each vectorized
    //! as in `covariances`, whose blocks lie on its diagonal): the planes that share the motion
    //! are correlated through it (rank 3n + 7 for n such planes, 3n + 5 calibrated), and
    //! RANK4's through the projection. The off-diagonal blocks are zero for DLT and for planes
    //! with their own DLT. Empty otherwise.
    CV_PROP_RW Mat jointCovariance;
    //! Per plane, how much the subspace costs it: the increase of its Sampson error from its
    //! own minimum (see `sigmas`) to the subspace-constrained homography, over
    //! \f$\hat\sigma_i^2\f$. Of the order of 5 when the shared-motion model holds
    //! (\f$\chi^2_5\f$ if the subspace were known exactly; less when the plane itself weighs much
    //! in the subspace); much larger values mean the plane does not share the motion of the
    //! others (or is mislabelled). Empty for DLT and RANK4.
    CV_PROP_RW std::vector<double> planeConsistency;
    //! Bit set of cv::RefineHomographiesStatus.
    CV_PROP_RW int status;
    //! Human-readable description of `status`.
    CV_PROP_RW String message;
    //! BUNDLE and ML: the refinement's objective ((17), (18) or the weighted Sampson error; in
    //! pixels^2 for (17), dimensionless otherwise) at the start and at the solution, and its
    //! Levenberg-Marquardt iterations; -1, -1, 0 for the other methods.
    CV_PROP_RW double refinementInitialCost;
    CV_PROP_RW double refinementCost;
    CV_PROP_RW int refinementIterations;
    //! BUNDLE and ML with camera matrices: the rotation \f$R\f$ (3x3 CV_64F) and unit
    //! translation \f$t\f$ (3x1 CV_64F) of the second camera, \f$X' = R X + t\f$, chosen among
    //! the motions that induce the same homographies (t <-> -t, and the "twisted pair") so that
    //! most points lie in front of both cameras; empty otherwise.
    CV_PROP_RW Mat rotation;
    CV_PROP_RW Mat translation;
    //! Model test: does one motion explain all planes? The statistic is the sum of
    //! `planeConsistency` over the m planes whose homography is determined (all n but those
    //! that set REFINE_HOMOGRAPHIES_PLANE_UNDETERMINED, whose DLT fits part of the noise),
    //! \f[T = \sum_i \frac{S_i(\hat{\mathcal{H}}_i) - S_i(\mathcal{H}^{DLT}_i)}{\hat\sigma_i^2},\f]
    //! with \f$S_i\f$ the Sampson error of plane i: the joint fit has \f$3m + 7\f$ unknowns
    //! (\f$3m + 5\f$ calibrated) against \f$8m\f$ for independent homographies, so \f$T\f$
    //! is about \f$\chi^2\f$ with `modelTestDof` \f$= 5m - 7\f$ (\f$5m - 5\f$) degrees of
    //! freedom when the model holds (a likelihood-ratio test of the nested models).
    //! `modelTestPValue` is the upper tail of T when the model holds, allowing for each
    //! \f$\hat\sigma_i\f$ being estimated on \f$2p_i - 8\f$ degrees of freedom (the pooled
    //! ones for a plane of 4 points): T is taken as a scaled F distribution with `modelTestDof`
    //! and \f$e\f$ degrees of freedom, its mean and variance matched (doc/method.md, Step 11),
    //! plus the heavy tail of each plane of 5 or 6 points (whose \f$1/\hat\sigma_i^2\f$ has
    //! infinite variance); with many points per plane \f$e \to \infty\f$ and it is
    //! \f$P(\chi^2 > T)\f$. With 5 or 6 points per plane the test is conservative. Computed
    //! by BUNDLE and ML only, whose homographies nearly minimize the Sampson error under the model
    //! (the statistic is then a likelihood ratio); -1, 0, -1 for the other methods, when fewer
    //! than 2 planes are determined, and when no plane has more than 4 points (no noise level
    //! can be estimated). SUBSPACE
    //! instead gives each plane that does not fit the motion its own DLT
    //! (REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE).
    CV_PROP_RW double modelTest;
    CV_PROP_RW int modelTestDof;
    CV_PROP_RW double modelTestPValue;
};

/** @brief Jointly refines the homographies of several planes seen in the same two views.

@param srcPoints One point set per plane in the first view (a vector with one element per plane,
not a single array): for each plane an Nx2 or Nx1x2 CV_32S/CV_32F/CV_64F Mat, or a
std::vector<Point> / std::vector<Point2f> / std::vector<Point2d>, N >= 4 (integer coordinates are
read as double, as findHomography does).
@param dstPoints The corresponding points in the second view, same layout and counts.
@param homographies Output: one 3x3 CV_64F homography per plane, \f$x' \sim \mathcal{H}_i x\f$
(srcPoints to dstPoints, as findHomography), scaled so that \f$h_{33} = 1\f$ when
\f$|h_{33}|\f$ is not tiny, else to unit Frobenius norm.
@param params Method and options, see RefineHomographiesParams.
@return The RMS symmetric transfer error (pixels) of the result over all input (inlier) points:
\f[ \sqrt{\frac{\sum_i\sum_j d(x'_j, \mathcal{H}_i x_j)^2 + d(x_j, \mathcal{H}_i^{-1} x'_j)^2}
{2 \sum_i p_i}} , \f]
infinite when a homography (or its inverse) sends a point to infinity, as the exact fit of a
degenerate plane can (two of its points onto one).

The SUBSPACE method (the default) follows Sect. 4.2 of @cite ChenSuter2009:
1. joint normalization \f$T, T'\f$ of all planes' points (13);
2. normalized DLT of every plane (11)-(12) (each plane normalized on its own, where the DLT is
   well conditioned, then expressed in the joint frame), its first-order covariance and noise
   level @cite ChenSuter2009JMIV;
3. the translation \f$t\f$ from the homographies (Sect. 3.2.1: \f$M\f$ of Appendix A from the
   pairs of at most 3 planes, those with the smallest covariance, so that its size stays bounded;
   its null space, from the SVD) and/or the epipole of the fundamental matrix;
4. minimization of (8) from each initialization, keeping the lower objective;
5. DLT of every plane constrained to the subspace \f$[u, U_t]\f$ (15)-(16), denormalization (14).

Beyond the paper, the result is checked plane by plane (RefineHomographiesReport::planeConsistency):
a plane that fits the subspace much worse than its noise allows has its covariance inflated and
(8) is solved again (up to 10 times); a plane still inconsistent, or whose constrained homography
is singular, receives its own DLT homography (status REFINE_HOMOGRAPHIES_INCONSISTENT_PLANE).
Before all this, a likelihood-ratio test decides whether a single homography explains every
plane (pure rotation, weak parallax); if so every plane receives it
(REFINE_HOMOGRAPHIES_SINGLE_HOMOGRAPHY). After it (the transfer step, also ours; only with
`weighted`), (8) is solved twice more from its solution, each column now the symmetric transfer
error (18) of its plane to second order about its homography in the subspace, and each plane
receives the model's column: two Gauss-Newton steps of (18). The first-order covariances of
(8) around the noisy DLTs are poor for a noisy or small plane; this takes SUBSPACE to within
1 % of bundle adjustment from the ground truth on most of the paper's protocol, for a quarter
more time. The report's `objective`, `iterations` and `initialization` are those of (8) before
it; `t`, `subspace`, `planeConsistency` and the covariances (RefineHomographiesReport::covariances,
with the uncertainty of the motion) are after it.

The BUNDLE and ML methods continue from there (or from the DLT, or from the caller's
homographies, see RefineHomographiesParams::refinementStart). The start \f$(A, t, v_i)\f$ is read
off the solution of (8) (\f$A = unvec(u)\f$, \f$v_i / d_i\f$), one per initialization that ran;
for the DLT and caller's starts it is step 1 of the Core algorithm for \f$t\f$ from their
\f$M\f$ (or the epipole when n = 2). Ceres' Levenberg-Marquardt then minimizes (18) (or (17))
over \f$A, t, v_i\f$ in the jointly normalized frame, the gauge fixed by \f$\|A\| = \|t\| = 1\f$
(manifolds) and \f$v_1 = 0\f$, from every start; the lowest objective wins. ML then minimizes the
reprojection error with latent corrected points from that solution. BUNDLE and ML refine every
plane, also those that the SUBSPACE estimate left with their own DLT, and also when one
homography explains all planes (the refinement then starts from it, \f$v_i = 0\f$, \f$t\f$ the
epipole); RefineHomographiesReport::planeConsistency is then measured against the refined
homographies. With camera matrices (RefineHomographiesParams::cameraMatrix1, cameraMatrix2) the
motion is calibrated, \f$\mathcal{H}_i \sim K'(R + t v_i^T)K^{-1}\f$, \f$R\f$ a unit quaternion.
The objective can have several minima (Sect. 5.1.3 of @cite ChenSuter2009): on the synthetic
protocol at \f$\sigma = 1\f$, BUNDLE from SUBSPACE and BUNDLE from the ground truth end in the same
minimum in about 92 % of the scenes.

With two planes the translation comes from the epipole of the points (INIT_EPIPOLE) or from the
homology \f$H_2 H_1^{-1}\f$ of the caller's homographies (INIT_INITIAL, START_INITIAL); when
neither is determined, cv::Exception names the arguments. The DLT method works for any number of
planes, RANK4 needs at least 5.

@note Invalid input (unequal numbers of point sets, fewer than 4 points in a plane, NaN/Inf
coordinates, degenerate point sets, wrong types or shapes, an unknown method) raises
cv::Exception naming the argument. When all planes are consistent with a single homography (pure
rotation), the translation is undefined: every plane receives the joint homography and the
report's status says so.

@sa findHomography, refineHomographiesWithReport
*/
CV_EXPORTS_W double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                                       OutputArrayOfArrays homographies,
                                       const RefineHomographiesParams& params =
                                           RefineHomographiesParams());

/** @brief Jointly refines homographies, with inlier selection and a report of the estimate.

@param srcPoints see refineHomographies.
@param dstPoints see refineHomographies.
@param homographies see refineHomographies.
@param report Output: translation, subspace, objective (8), iterations, winning
initialization, per-plane \f$\hat\sigma_i\f$ and covariances, status.
@param params see RefineHomographiesParams.
@param masks Optional per-plane inlier masks (Nx1 or 1xN CV_8U, nonzero = inlier), e.g. the masks
of findHomography(..., RANSAC). Outliers are ignored everywhere, including in the returned error.
@param initialHomographies Optional per-plane 3x3 homographies (e.g. from findHomography with
RANSAC). When given without masks, the inliers of each plane are its points whose symmetric
transfer error under the initial homography is below params.inlierThreshold. The estimate itself
always starts from the DLT of the inliers, which the first-order covariances refer to.

Each plane must keep at least 4 inliers.

@sa refineHomographies, findHomography
*/
CV_EXPORTS_AS(refineHomographiesWithReport)
double refineHomographies(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                          OutputArrayOfArrays homographies,
                          CV_OUT RefineHomographiesReport& report,
                          const RefineHomographiesParams& params = RefineHomographiesParams(),
                          InputArrayOfArrays masks = noArray(),
                          InputArrayOfArrays initialHomographies = noArray());

/** @brief Parameters of cv::findMultipleHomographies.

The inlier threshold is estimated from the matches by default. The other defaults were chosen
on AdelaideRMF (@cite Wong2011), see doc/discovery.md, which also has a synthetic benchmark
(2-8 planes, 0-60 % false matches, 0.25-3 px of noise, 320-4000 px images).

@sa findMultipleHomographies
*/
struct CV_EXPORTS_W_SIMPLE MultipleHomographiesParams
{
    CV_WRAP MultipleHomographiesParams();

    //! Inlier threshold \f$\epsilon\f$ in pixels on the symmetric transfer distance
    //! \f$\sqrt{(d(x', \mathcal{H} x)^2 + d(x, \mathcal{H}^{-1} x')^2) / 2}\f$, or 0 (the
    //! default) to estimate it from the matches as \f$6\hat\sigma\f$. \f$\hat\sigma\f$ is the
    //! noise level of the matches that a fit at 6 px labels: the maximum-likelihood scale of
    //! their distances truncated at the threshold (isotropic Gaussian noise, so that the squared
    //! distance is exponential with mean \f$4\sigma^2\f$), all planes pooled. The
    //! planes are fitted again at the new threshold until it moves by less than 10 % (at most 4
    //! fits, each threshold at most 3 times the previous). The matches are then classified at
    //! 3 times that threshold (see findMultipleHomographies). A fixed value is used for both
    //! and suits planes whose relief or lens distortion is larger than the noise and of known
    //! size.
    CV_PROP_RW double threshold;
    //! Most planes reported. 8 by default.
    CV_PROP_RW int maxPlanes;
    //! Fewest points a plane may keep; it is also the price of a plane in the energy (a plane is
    //! added only when it explains about half that many points better). 15 by default.
    CV_PROP_RW int minInliers;
    //! Number of 4-point proposals, each drawn from a point and three of its nearest neighbours
    //! in the first image. 1500 by default.
    CV_PROP_RW int proposals;
    //! Neighbourhood size of the proposals (nearest neighbours in the first image). 10 by default.
    CV_PROP_RW int neighbors;
    //! Weight w of the neighbourhood term: a match pays w times the fraction of its nearest
    //! neighbours (params.neighbors, first view) that lie on another plane. 0.5 by default;
    //! 0 labels every match by its own residuals alone.
    CV_PROP_RW double spatialWeight;
    //! Estimator of the final homographies, a cv::RefineHomographiesMethod:
    //! REFINE_HOMOGRAPHIES_BUNDLE by default. With REFINE_HOMOGRAPHIES_DLT each plane keeps its
    //! own least-squares homography and no shared motion is imposed (RANK4 is not accepted).
    //! BUNDLE and ML stop here when a step changes their chi-square by less than 1e-3, not
    //! 1e-10: within a few hundredths of a standard deviation of their minimum. For the last
    //! digits, pass the labelled planes to refineHomographies.
    CV_PROP_RW int refineMethod;
    //! Seed of the proposals' random sampling: the same input and seed give the same output.
    CV_PROP_RW int seed;
};

/** @brief Finds the planes among the matches of two views and their jointly refined homographies.

@param srcPoints Matches in the first view: an Nx2 or Nx1x2 CV_32S/CV_32F/CV_64F array or a
std::vector<Point> / std::vector<Point2f> / std::vector<Point2d>.
@param dstPoints The corresponding points of the second view, same layout and count.
@param homographies Output: one 3x3 CV_64F homography per plane found,
\f$x' \sim \mathcal{H}_k x\f$, ordered by decreasing number of points, scaled as
refineHomographies does.
@param labels Output: Nx1 CV_32S, the plane index k of each match (into `homographies`) or -1 for
an outlier (a false match, or a match on no plane found).
@param params see MultipleHomographiesParams.
@return The number of planes found (0 when none has params.minInliers points; then `labels` is
all -1 and `homographies` empty).

The planes are found by minimizing an energy of the labelling (@cite Isack2012):
\f[ E(L, \{\mathcal{H}_k\}) = \sum_j
    \min\left(\frac{d^2(j, \mathcal{H}_{l_j})}{\epsilon^2}, 1\right) + \lambda\, |\{k\}| , \f]
an outlier costing 1, each plane \f$\lambda = \f$ params.minInliers / 2, \f$\epsilon\f$ =
params.threshold (or its estimate, see MultipleHomographiesParams::threshold) and \f$d\f$ the
symmetric transfer distance; the assignment adds a
neighbourhood term (params.spatialWeight) between plane labels. Planes are proposed by
4-point samples of spatial neighbours; a greedy step adds the proposal that lowers \f$E\f$ most
(among those that would take params.minInliers matches), then assignment, least-squares
re-estimation (normalized DLT and one Sampson reweighting step), removal of a plane whose
removal lowers \f$E\f$, the merge of two planes into one refitted plane when that lowers
\f$E\f$ (for this decision with the Sampson distance in place of \f$d\f$: the halves of a strongly
tilted plane fit better than the whole under the transfer distance) and further greedy
additions alternate until the labels stop changing. Two moves
follow, each kept when \f$E\f$ ends lower: a plane grown from a proposal on the matches no
plane explains (or, when no proposal would take params.minInliers of them, from proposals
drawn among those matches alone), and the merge of least increase of \f$E\f$ followed by the
alternation. With two or
more planes the homographies are then refined jointly by refineHomographies
(params.refineMethod), so that they share one camera motion, i.e. one fundamental matrix
\f$F \sim [e']_\times \mathcal{H}_k\f$ for every k, and the matches are re-assigned to the
refined homographies. A plane that keeps fewer than half its points under its refined homography
is incompatible with the shared motion (a spurious plane, or a moving object). One plane is
then removed, the others' points are re-assigned, and the refinement runs again: with 4 or
more planes the flagged plane without which the others agree best under their own joint motion,
with 2 or 3 the one of largest RefineHomographiesReport::planeConsistency. Last, the epipole of the
shared motion (of the refinement, or for one plane from its parallax, \f$F = [e']_\times
\mathcal{H}\f$) recovers outliers that lie within 3 \f$\epsilon\f$ of a plane's homography and
within \f$\epsilon / 2\f$ of its epipolar line, with most of their neighbours on that plane:
relief and lens distortion move a plane's matches along the epipolar lines, false matches
rarely stay on them. With the estimated threshold, the matches are classified (the planes whose
removal lowers \f$E\f$ removed, the matches assigned once more, and then the epipolar step) at 3
times the threshold of the fit: real matches' errors have heavier tails than Gaussian noise,
and once the planes are fixed a wider threshold only adds the false matches that fall near a
plane by chance, while a surface with relief found as two planes becomes one again. Each plane
assigns its matches at 3 times the threshold of its own matches' noise level where that is below
the pooled one (doc/discovery.md, step 5). A threshold given in params.threshold is used for
the fit and the classification alike.

The proposals come from spatial neighbours: each plane must occupy its own region of the first
image, as real surfaces do. Planes whose matches are interleaved over the same region (e.g.
synthetic planes drawn over the whole image) are not found.

@note Fewer than 4 matches, or no plane with params.minInliers points, give 0 planes and all
labels -1. Unequal counts, NaN/Inf coordinates, wrong types and invalid parameters raise
cv::Exception naming the argument.

@sa refineHomographies, findHomography, labelMisclassification
*/
CV_EXPORTS_W int findMultipleHomographies(InputArray srcPoints, InputArray dstPoints,
                                          OutputArrayOfArrays homographies, OutputArray labels,
                                          const MultipleHomographiesParams& params =
                                              MultipleHomographiesParams());

/** @brief Misclassification error of a labelling against a reference labelling.

The fraction of the points whose label differs from the reference after the best one-to-one
matching of the label values (Hungarian algorithm on the contingency table), every distinct
value being one class, outliers included (e.g. -1 of findMultipleHomographies against 0 of
AdelaideRMF): the measure of multi-model fitting benchmarks such as @cite Wong2011.

@param labels N integer labels (CV_32S, any shape with N elements).
@param groundTruth N reference labels, same count.
@return The misclassified fraction, in [0, 1].
*/
CV_EXPORTS_W double labelMisclassification(InputArray labels, InputArray groundTruth);

} // namespace cv

//! @}

#endif // OPENCV_MULTIHOMOGRAPHY_HPP
