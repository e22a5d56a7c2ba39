% The paper's FFSMC case (Section 5.1, Table 1) as an Octave/MATLAB user would write it: a
% plain loop, classical RK4 (ode4), h = 0.001, t_f = 10.
%
% Same equations and same reading as fxsmc (configs/paper/ffsmc.toml, derivatives =
% "backward-difference"): x1', x1'' and q' are backward differences of the sampled x1 and of
% q = e1' - int p dt, computed once per step at t_k and held over the four RK4 stages; a
% difference whose stencil lacks samples is 0. The controller reads only x1 and its own states.
%
% Prints one JSON line: the Table 2 metrics (trapezoid IAE/ISV, eq. 29-30) and the wall time of
% the simulation loop (interpreter start-up excluded).
% Usage: octave --no-gui --quiet ffsmc_loop.m [t_final [step]]
1;

function P = params()
  P.a = [7 7 30 10];  P.b = [7 7 30 10];        % Table 1, FFSMC column
  P.pq = 101/103;     P.mn = 105/103;
  P.iota = [0.1 0.1]; P.r = [0.1 0.1];  P.c = 1e-4 * ones(1, 5);
  P.beta1 = 0.5;      P.beta2 = 1.1;    P.eps = 1e-9;   % singularity_eps (interp-9)
  J = 1; B = 2; MGL = 10;                               % eq. (32)
  P.th1 = -B / J;  P.th2 = -MGL / J;  P.inv_j = 1 / J;  P.eta = 1;  P.ddot = 1.1;
end

function y = sig(a, b)            % Definition 1, sig^b(a) = |a|^b sign(a); sign(0) = 0
  y = sign(a) * abs(a)^b;
end

function y = absp(a, b)           % |a|^b with |0|^b = 0
  if a == 0
    y = 0;
  else
    y = abs(a)^b;
  end
end

function y = AB(P, j, rho)        % A_j + B_j, eq. (12)
  y = P.a(j) * sig(rho, P.pq) + P.b(j) * sig(rho, P.mn);
end

function r = reference(t)         % eq. (35): [x1d x2d x2d']
  r = [cos(t), -sin(t), -cos(t)];
end

function d = disturbance(t, x1, x2)   % eq. (35)
  d = 0.1 * hypot(x1, x2) + 0.1 * sin(10 * t);
end

function [u, dhat, Z, rate] = controller(P, x1, c, est, ref)   % eq. (12)-(15)
  xh1 = c(1); xh11 = c(2); xh2 = c(3); u1 = c(4); h = c(5); Pint = c(6); Xi = c(7);
  f_hat = P.th1 * xh2 + P.th2 * sin(x1);
  d1 = abs(P.th1) * (abs(xh2) + P.eta);
  d2 = abs(P.th1) * (abs(P.c(1) * xh2) + d1 + P.ddot);
  e1 = x1 - ref(1);
  e1dot = est(1) - ref(2);
  s1 = e1dot + AB(P, 1, e1);
  dab1 = P.a(1) * P.pq * max(abs(e1), P.eps)^(P.pq - 1) * e1dot ...
       + P.b(1) * P.mn * absp(e1, P.mn - 1) * e1dot;
  ab2 = AB(P, 2, s1);
  xt1 = xh1 - x1;
  ab3 = AB(P, 3, xt1);
  xh1dot = -ab3 + xh11;
  sigma = (xh1dot - est(1)) + ab3;
  q = e1dot - Pint;
  Z = h - q;
  xi = Z + Xi;
  ab4 = AB(P, 4, Z);
  h1 = -(P.r(1) * absp(xi, P.beta1) + P.r(2) * absp(xi, P.beta2)) * sign(xi);
  dhat = h1 - ab4 + est(3);
  u = (-f_hat + ref(3) - dab1 - ab2 - dhat + u1) / P.inv_j;
  gu = P.inv_j * u;
  xh2dot = -P.c(1) * xh2 + f_hat + gu;
  s2 = ((est(2) - ref(3)) + dab1) + ab2;
  w = abs(xh2) + P.eta;
  q1 = -P.c(2) * absp(sigma, P.beta1) - P.c(3) * w^P.beta1 ...
       - P.c(4) * absp(sigma, P.beta2) - P.c(5) * w^P.beta2;
  Q = -2 * (abs(dhat) + d1) - abs(P.c(1) * xh2) + q1;
  k = d2 + P.iota(1) * absp(s2, P.beta1) + P.iota(2) * absp(s2, P.beta2);
  rate = [xh1dot; Q * sign(sigma) + f_hat + gu; xh2dot; -k * sign(s2); dhat; ...
          f_hat + gu - ref(3); ab4];
end

function dx = rhs(P, t, x, est)
  [u, ~, ~, rate] = controller(P, x(1), x(3:9), est, reference(t));
  dx = [x(2); P.th1 * x(2) + P.th2 * sin(x(1)) + P.inv_j * u + disturbance(t, x(1), x(2)); rate];
end

function v = trapz_u(v, h)        % eq. (29)-(30), uniform step
  v = (0.5 * (v(1) + v(end)) + sum(v(2:end-1))) * h;
end

args = argv();
t_final = 10;  h = 1e-3;
if numel(args) >= 1, t_final = str2double(args{1}); end
if numel(args) >= 2, h = str2double(args{2}); end

tic;  c0 = cputime();
P = params();
n = round(t_final / h);
x = [2; -1; 0; 0; 0; 0; 0; 0; 0];          % eq. (34); xhat11 = xhat2
inv_h = 1 / h;  y = [0 0 0];  q0 = 0;  count = 0;
rows = zeros(n + 1, 9);
for k = 0:n
  t = k * h;
  ref = reference(t);
  % Backward differences at t_k, held over the RK4 stages (0 until the stencil has samples).
  y = [x(1), y(1), y(2)];  q_prev = q0;  count = count + 1;
  est = [0 0 0];
  if count >= 2, est(1) = (y(1) - y(2)) * inv_h; end
  if count >= 3, est(2) = (y(1) - 2 * y(2) + y(3)) * inv_h * inv_h; end
  q0 = (est(1) - ref(2)) - x(8);
  if count >= 3, est(3) = (q0 - q_prev) * inv_h; end
  [u, dhat, Z] = controller(P, x(1), x(3:9), est, ref);
  d = disturbance(t, x(1), x(2));
  rows(k + 1, :) = [u, x(1) - ref(1), x(2) - ref(2), x(3) - ref(1), x(5) - ref(2), ...
                    x(3) - x(1), x(5) - x(2), Z, dhat - d];
  if k == n, break; end
  k1 = rhs(P, t, x, est);                       % RK4 (ode4)
  k2 = rhs(P, t + h / 2, x + (h / 2) * k1, est);
  k3 = rhs(P, t + h / 2, x + (h / 2) * k2, est);
  k4 = rhs(P, t + h, x + h * k3, est);
  x = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
end
m = [trapz_u(rows(:, 1).^2, h), arrayfun(@(i) trapz_u(abs(rows(:, i)), h), 2:9)];
wall = toc;  cpu = cputime() - c0;
names = {"ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1", "IAE_xtilde2", ...
         "IAE_Z", "IAE_dtilde"};
fields = cellfun(@(nm, v) sprintf('"%s": %.17g', nm, v), names, num2cell(m), "UniformOutput", false);
printf('{"peer": "octave-loop", "metrics": {%s}, "wall_s": %.9g, "cpu_s": %.9g}\n', strjoin(fields, ", "), wall, cpu);
