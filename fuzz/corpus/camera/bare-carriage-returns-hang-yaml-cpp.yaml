%YAML:1;      nuln%;-
'   ''':'''''era_from_world:1.00
-102,    ;      nuln%;-
'   '''''''''era_from_world:1.00
-102,     
---%Y;      nuln%;-
'   '''''''''era_from_world:1.00
-102,    ;      nuln%;-
'   '''''''''era_from_world:1.00
,102,     
---%Yn;     
---%Yn;    %Y