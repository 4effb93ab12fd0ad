<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="uk_UA" sourcelanguage="en">
<context>
    <name>AllanPlot</name>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="351"/>
        <source>%1 region</source>
        <translation>Область %1</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="352"/>
        <source>%1 region · %2</source>
        <translation>Область %1 · %2</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="363"/>
        <source>non-Gaussian: interval unreliable</source>
        <translation>негаусові: інтервал ненадійний</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="441"/>
        <source>%1: the data leave the model&apos;s 95 % band here</source>
        <translation>%1: тут дані виходять за 95 % смугу моделі</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="448"/>
        <source>%1 fit (%2)</source>
        <translation>%1 підгонка (%2)</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="458"/>
        <source>Averaging time τ (s)</source>
        <translation>Час усереднення τ (с)</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="459"/>
        <source>Allan deviation σ(τ)</source>
        <translation>Девіація Аллана σ(τ)</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="498"/>
        <source>%1 proposed</source>
        <translation>%1 — пропозиція</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="655"/>
        <location filename="../ui/plot/allan_plot.cpp" line="667"/>
        <source>fitted model</source>
        <translation>підібрана модель</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="686"/>
        <source>%1 term</source>
        <translation>складова %1</translation>
    </message>
    <message>
        <location filename="../ui/plot/allan_plot.cpp" line="698"/>
        <source>τ_opt (minimum)</source>
        <translation>τ_opt (мінімум)</translation>
    </message>
</context>
<context>
    <name>AnalysisDocument</name>
    <message>
        <location filename="../ui/model/analysis_document.cpp" line="205"/>
        <source>the added runs&apos; axes (%1) differ from the session&apos;s (%2)</source>
        <translation>осі доданих записів (%1) відрізняються від осей сеансу (%2)</translation>
    </message>
    <message>
        <location filename="../ui/model/analysis_document.cpp" line="218"/>
        <source>added runs must be imported with the session&apos;s import options</source>
        <translation>додані записи слід імпортувати з параметрами імпорту сеансу</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/model/analysis_document.cpp" line="238"/>
        <source>%n run(s)</source>
        <translation>
            <numerusform>%n запис</numerusform>
            <numerusform>%n записи</numerusform>
            <numerusform>%n записів</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>CurveGroups</name>
    <message>
        <location filename="../ui/model/curve_groups.cpp" line="35"/>
        <source>Angular rate (%1)</source>
        <translation>Кутова швидкість (%1)</translation>
    </message>
    <message>
        <location filename="../ui/model/curve_groups.cpp" line="36"/>
        <source>Acceleration (%1)</source>
        <translation>Прискорення (%1)</translation>
    </message>
    <message>
        <location filename="../ui/model/curve_groups.cpp" line="39"/>
        <source>Data</source>
        <translation>Дані</translation>
    </message>
</context>
<context>
    <name>ModelSummary</name>
    <message>
        <location filename="../ui/model/model_summary.cpp" line="22"/>
        <source>off: the requested terms are fitted as given</source>
        <translation>вимкнено: запитані складові підганяються як задано</translation>
    </message>
    <message>
        <location filename="../ui/model/model_summary.cpp" line="24"/>
        <source>on, not applied: it needs the weighted fit method; the requested terms are fitted as given</source>
        <translation>увімкнено, не застосовано: потрібен метод зваженої підгонки; запитані складові підганяються як задано</translation>
    </message>
    <message>
        <location filename="../ui/model/model_summary.cpp" line="27"/>
        <source>on: the requested terms are the starting set, extended by Q, R, a Gauss–Markov term or a sinusoid where the data ask; curves with a region fit the requested terms as given</source>
        <translation>увімкнено: запитані складові — початковий набір, який доповнюється Q, R, складовою Гаусса–Маркова або синусоїдою там, де цього вимагають дані; криві з областю підганяються запитаними складовими як задано</translation>
    </message>
    <message>
        <location filename="../ui/model/model_summary.cpp" line="31"/>
        <source>on: the requested terms are the starting set, extended by Q, R, a Gauss–Markov term or a sinusoid where the data ask</source>
        <translation>увімкнено: запитані складові — початковий набір, який доповнюється Q, R, складовою Гаусса–Маркова або синусоїдою там, де цього вимагають дані</translation>
    </message>
</context>
<context>
    <name>PlotContent</name>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="18"/>
        <source>Allan deviation σ(τ)</source>
        <translation>Девіація Аллана σ(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="19"/>
        <source>Overlapping Allan deviation σ(τ)</source>
        <translation>Девіація Аллана з перекриттям σ(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="20"/>
        <source>Modified Allan deviation mod σ(τ)</source>
        <translation>Модифікована девіація Аллана mod σ(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="21"/>
        <source>Time deviation x(τ)</source>
        <translation>Часова девіація x(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="22"/>
        <source>Hadamard deviation H(τ)</source>
        <translation>Девіація Адамара H(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="23"/>
        <source>Overlapping Hadamard deviation H(τ)</source>
        <translation>Девіація Адамара з перекриттям H(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="24"/>
        <source>Total deviation σ_tot(τ)</source>
        <translation>Повна девіація σ_tot(τ)</translation>
    </message>
    <message>
        <location filename="../ui/model/plot_content.cpp" line="62"/>
        <source>%1 (classic)</source>
        <translation>%1 (класична)</translation>
    </message>
</context>
<context>
    <name>PlotExporter</name>
    <message>
        <location filename="../ui/plot/plot_exporter.cpp" line="33"/>
        <location filename="../ui/plot/plot_exporter.cpp" line="41"/>
        <location filename="../ui/plot/plot_exporter.cpp" line="89"/>
        <location filename="../ui/plot/plot_exporter.cpp" line="107"/>
        <source>Allan deviation</source>
        <translation>Девіація Аллана</translation>
    </message>
    <message>
        <location filename="../ui/plot/plot_exporter.cpp" line="54"/>
        <location filename="../ui/plot/plot_exporter.cpp" line="120"/>
        <source>Could not write %1</source>
        <translation>Не вдалося записати %1</translation>
    </message>
</context>
<context>
    <name>ProjectFile</name>
    <message>
        <location filename="../ui/project/project_file.cpp" line="69"/>
        <source>not a project file (the JSON is not an object)</source>
        <translation>це не файл проєкту (JSON не є об’єктом)</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="72"/>
        <source>not an Allanite project (&quot;format&quot; is not &quot;%1&quot;)</source>
        <translation>це не проєкт Allanite («format» не «%1»)</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="75"/>
        <source>the project has no valid schema_version</source>
        <translation>у проєкті немає дійсного schema_version</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="79"/>
        <source>the project was written by a newer Allanite (%1, schema %2); this version reads schema %3 and older</source>
        <translation>проєкт записано новішою версією Allanite (%1, схема %2); ця версія читає схему %3 і старші</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="118"/>
        <location filename="../ui/project/project_file.cpp" line="122"/>
        <source>invalid project file: %1</source>
        <translation>недійсний файл проєкту: %1</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="65"/>
        <source>not a valid project file (%1)</source>
        <translation>недійсний файл проєкту (%1)</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="132"/>
        <location filename="../ui/project/project_file.cpp" line="136"/>
        <location filename="../ui/project/project_file.cpp" line="139"/>
        <source>cannot save the project: %1</source>
        <translation>не вдалося зберегти проєкт: %1</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="146"/>
        <source>the project file does not exist</source>
        <translation>файл проєкту не існує</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="147"/>
        <source>is a directory, not a project file</source>
        <translation>це каталог, а не файл проєкту</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="150"/>
        <source>cannot read the project: %1</source>
        <translation>не вдалося прочитати проєкт: %1</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="152"/>
        <source>the file is too large to be a project</source>
        <translation>файл завеликий для проєкту</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="179"/>
        <source>data file %1 of the project is missing (looked for %2 and %3)</source>
        <translation>файл даних %1 проєкту відсутній (шукали %2 і %3)</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="186"/>
        <source>data file %1 changed since the project was saved (SHA-256 %2, expected %3)</source>
        <translation>файл даних %1 змінився після збереження проєкту (SHA-256 %2, очікувалося %3)</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="196"/>
        <source>no such file</source>
        <translation>файл не існує</translation>
    </message>
    <message>
        <location filename="../ui/project/project_file.cpp" line="209"/>
        <source>no data file %1 in the project</source>
        <translation>у проєкті немає файлу даних %1</translation>
    </message>
</context>
<context>
    <name>RecordPlot</name>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="55"/>
        <source>Allan deviation</source>
        <translation>Девіація Аллана</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="56"/>
        <source>Overlapping Allan deviation</source>
        <translation>Девіація Аллана з перекриттям</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="57"/>
        <source>Modified Allan deviation</source>
        <translation>Модифікована девіація Аллана</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="58"/>
        <source>Time deviation</source>
        <translation>Часова девіація</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="59"/>
        <source>Hadamard deviation</source>
        <translation>Девіація Адамара</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="60"/>
        <source>Overlapping Hadamard deviation</source>
        <translation>Девіація Адамара з перекриттям</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="61"/>
        <source>Total deviation</source>
        <translation>Повна девіація</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="115"/>
        <source>Averaging time τ (s)</source>
        <translation>Час усереднення τ (с)</translation>
    </message>
    <message>
        <location filename="../ui/export/record_plot.cpp" line="116"/>
        <source>Residual (%)</source>
        <translation>Залишок (%)</translation>
    </message>
</context>
<context>
    <name>ReportWriter</name>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="39"/>
        <source>Q (quantisation)</source>
        <translation>Q (квантування)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="40"/>
        <source>N (white noise)</source>
        <translation>N (білий шум)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="41"/>
        <source>B (bias instability)</source>
        <translation>B (нестабільність зміщення)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="42"/>
        <source>K (rate random walk)</source>
        <translation>K (випадкове блукання швидкості)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="43"/>
        <source>R (rate ramp)</source>
        <translation>R (лінійний дрейф)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="50"/>
        <source>Allan deviation (ADEV)</source>
        <translation>девіація Аллана (ADEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="51"/>
        <source>overlapping Allan deviation (OADEV)</source>
        <translation>девіація Аллана з перекриттям (OADEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="52"/>
        <source>modified Allan deviation (MDEV)</source>
        <translation>модифікована девіація Аллана (MDEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="53"/>
        <source>time deviation (TDEV)</source>
        <translation>часова девіація (TDEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="54"/>
        <source>Hadamard deviation (HDEV)</source>
        <translation>девіація Адамара (HDEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="55"/>
        <source>overlapping Hadamard deviation (OHDEV)</source>
        <translation>девіація Адамара з перекриттям (OHDEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="56"/>
        <source>total deviation (TOTDEV)</source>
        <translation>повна девіація (TOTDEV)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="71"/>
        <source>&lt; %1 (not resolved)</source>
        <translation>&lt; %1 (не визначено)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="72"/>
        <location filename="../ui/export/report_writer.cpp" line="103"/>
        <source>not resolved</source>
        <translation>не визначено</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="102"/>
        <source>&lt; %1 %2 (not resolved)</source>
        <translation>&lt; %1 %2 (не визначено)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="158"/>
        <source>Fit residuals</source>
        <translation>Залишки підгонки</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="158"/>
        <source>Allan deviation</source>
        <translation>Девіація Аллана</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="307"/>
        <source>page %1</source>
        <translation>сторінка %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="381"/>
        <source>%1 — created %2 — %3</source>
        <translation>%1 — створено %2 — %3</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="382"/>
        <source>session</source>
        <translation>сеанс</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="385"/>
        <source>Data provenance</source>
        <translation>Походження даних</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="387"/>
        <source>Simulated data (no input files).</source>
        <translation>Змодельовані дані (без вхідних файлів).</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <location filename="../ui/export/report_writer.cpp" line="404"/>
        <source>#</source>
        <translation>№</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <source>File</source>
        <translation>Файл</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="354"/>
        <source>heavy-tailed: χ² intervals unreliable</source>
        <translation>важкі хвости: інтервали χ² ненадійні</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="354"/>
        <source>close to Gaussian</source>
        <translation>близький до гауссового</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="359"/>
        <source>Spikes and heavy tails (per axis)</source>
        <translation>Викиди та важкі хвости (за осями)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <source>Axis</source>
        <translation>Вісь</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <source>Spikes</source>
        <translation>Викиди</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <source>First lines</source>
        <translation>Перші рядки</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <source>Excess kurtosis</source>
        <translation>Надлишковий ексцес</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="363"/>
        <source>Beyond 5 robust SD (%)</source>
        <translation>Понад 5 робастних СКВ (%)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="364"/>
        <source>Verdict</source>
        <translation>Висновок</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <source>Rows</source>
        <translation>Рядки</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <source>Rate (Hz)</source>
        <translation>Частота (Гц)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <source>Duration (s)</source>
        <translation>Тривалість (с)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="390"/>
        <source>Size (bytes)</source>
        <translation>Розмір (байт)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="399"/>
        <source>not recorded</source>
        <translation>не записано</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="404"/>
        <source>SHA-256 of the file</source>
        <translation>SHA-256 файлу</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="408"/>
        <source>Import warnings</source>
        <translation>Попередження імпорту</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="411"/>
        <source>The importer reported no warnings.</source>
        <translation>Імпортер не повідомив про попередження.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="417"/>
        <source>Settings</source>
        <translation>Налаштування</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="420"/>
        <source>Setting</source>
        <translation>Параметр</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="420"/>
        <source>Value</source>
        <translation>Значення</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="432"/>
        <source>Statistic</source>
        <translation>Статистика</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="433"/>
        <source>τ grid</source>
        <translation>Сітка τ</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="434"/>
        <source>Estimator</source>
        <translation>Оцінювач</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="434"/>
        <source>robust (M-estimator, its own intervals)</source>
        <translation>робастний (M-оцінювач, власні інтервали)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="434"/>
        <source>classic</source>
        <translation>класичний</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="435"/>
        <source>Confidence level</source>
        <translation>Довірчий рівень</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="435"/>
        <source>no intervals</source>
        <translation>без інтервалів</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="436"/>
        <source>Fit method</source>
        <translation>Метод підгонки</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="437"/>
        <source>Requested terms</source>
        <translation>Запитані складові</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="438"/>
        <source>Model selection</source>
        <translation>Вибір моделі</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="439"/>
        <source>Regions</source>
        <translation>Області</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="439"/>
        <source>none (every term fitted to the whole curve)</source>
        <translation>немає (кожну складову підібрано по всій кривій)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="440"/>
        <source>Import: %1</source>
        <translation>Імпорт: %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="452"/>
        <source>angular rate (%1)</source>
        <translation>кутова швидкість (%1)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="453"/>
        <source>acceleration (%1)</source>
        <translation>прискорення (%1)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="459"/>
        <source>Noise coefficients (Table 2)</source>
        <translation>Коефіцієнти шуму (таблиця 2)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="460"/>
        <source>Fitted noise-model coefficients in SI units with 1σ uncertainties. A term marked “not resolved” is not determined by the data; its bound is shown instead.</source>
        <translation>Підібрані коефіцієнти моделі шуму в одиницях SI з похибками 1σ. Складова з позначкою «не визначено» не визначається даними; замість неї показано її межу.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="465"/>
        <source>Table 2: %1</source>
        <translation>Таблиця 2: %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="473"/>
        <location filename="../ui/export/report_writer.cpp" line="498"/>
        <source>Run · axis</source>
        <translation>Запис · вісь</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="475"/>
        <source>χ²/dof</source>
        <translation>χ²/ст. св.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="485"/>
        <source>Bias-estimation accuracy</source>
        <translation>Точність оцінювання зміщення</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="486"/>
        <source>τ_opt is the averaging time with the smallest Allan variance of the model; σ²_min is that variance, the best accuracy of a bias estimated by averaging (Rudyk, eq. 10–11). 1σ uncertainties.</source>
        <translation>τ_opt — час усереднення з найменшою варіацією Аллана моделі; σ²_min — ця варіація, найкраща точність зміщення, оціненого усередненням (Рудик, рівн. 10–11). Похибки 1σ.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="491"/>
        <source>Bias accuracy: %1</source>
        <translation>Точність зміщення: %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="498"/>
        <source>τ_opt (s)</source>
        <translation>τ_opt (с)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="498"/>
        <source>σ²_min (%1)</source>
        <translation>σ²_min (%1)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="499"/>
        <source>σ_min (%1)</source>
        <translation>σ_min (%1)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="499"/>
        <source>Note</source>
        <translation>Примітка</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="503"/>
        <source>no minimum</source>
        <translation>мінімуму немає</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="512"/>
        <source>Quantity</source>
        <translation>Величина</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="512"/>
        <location filename="../ui/export/report_writer.cpp" line="539"/>
        <source>Unit</source>
        <translation>Одиниця</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="525"/>
        <source>%1 samples of %2, τ₀ = %3 s, %4 points on the curve.</source>
        <translation>%1 відліків %2, τ₀ = %3 с, %4 точок на кривій.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="533"/>
        <source>□ %1 of the %2 points (open squares, dashed intervals) are fed by clearly non-Gaussian differences: their intervals are unreliable.</source>
        <translation>□ %1 з %2 точок (порожні квадрати, пунктирні інтервали) обчислено з явно негаусових різниць: їхні інтервали ненадійні.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="539"/>
        <source>Term</source>
        <translation>Складова</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="539"/>
        <source>Coefficient ± 1σ</source>
        <translation>Коефіцієнт ± 1σ</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="539"/>
        <source>Region (s)</source>
        <translation>Область (с)</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="539"/>
        <source>Datasheet units</source>
        <translation>Одиниці довідкових даних</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="545"/>
        <location filename="../ui/export/report_writer.cpp" line="551"/>
        <location filename="../ui/export/report_writer.cpp" line="555"/>
        <source>whole curve</source>
        <translation>уся крива</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="549"/>
        <source>Gauss–Markov σ, T</source>
        <translation>Гаусса–Маркова σ, T</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="549"/>
        <source>Gauss–Markov %1 σ, T</source>
        <translation>Гаусса–Маркова %1 σ, T</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="553"/>
        <source>Sinusoid A, f</source>
        <translation>Синусоїда A, f</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="557"/>
        <source>Model %1, fitted over τ from %2 s (%3).</source>
        <translation>Модель %1, підігнана за τ від %2 с (%3).</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="560"/>
        <source>Model %1, fitted over τ from %2 s (%3). Selection: %4.</source>
        <translation>Модель %1, підігнана за τ від %2 с (%3). Вибір: %4.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="566"/>
        <source>%1–%2 s</source>
        <translation>%1–%2 с</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="567"/>
        <source>The model does not describe this curve (χ²/dof %1, p = %2; %3 % of the fitted points inside its 95 % band): the curve has structure the model lacks, its σ are inflated by √(χ²/dof) = %4, and the numbers above are to be read with care. Misfit at τ: %5.</source>
        <translation>Модель не описує цю криву (χ²/ст. св. %1, p = %2; %3 % підігнаних точок у її 95 % смузі): крива має структуру, якої бракує моделі, її σ збільшено в √(χ²/ст. св.) = %4 раза, тож числа вище слід читати обережно. Невідповідність при τ: %5.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="573"/>
        <source>none named</source>
        <translation>не названо</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="576"/>
        <source>Fit residuals (σ − model)/model, χ²/dof = %1</source>
        <translation>Залишки підгонки (σ − модель)/модель, χ²/ст. св. = %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="580"/>
        <source>No noise model was fitted to this axis.</source>
        <translation>Для цієї осі модель шуму не підбиралася.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="585"/>
        <source>Notes</source>
        <translation>Примітки</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="663"/>
        <source>Generated by %1 on %2.</source>
        <translation>Створено %1 %2.</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="705"/>
        <location filename="../ui/export/report_writer.cpp" line="713"/>
        <location filename="../ui/export/report_writer.cpp" line="773"/>
        <source>cannot write the report: %1</source>
        <translation>не вдалося записати звіт: %1</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="726"/>
        <source>cannot start the PDF writer</source>
        <translation>не вдалося запустити запис PDF</translation>
    </message>
    <message>
        <location filename="../ui/export/report_writer.cpp" line="698"/>
        <source>the report file must end in .pdf or .html: %1</source>
        <translation>файл звіту має закінчуватися на .pdf або .html: %1</translation>
    </message>
</context>
<context>
    <name>Table2Columns</name>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="62"/>
        <source>%1 %2 (s)</source>
        <translation>%1 %2 (с)</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="63"/>
        <source>%1 %2 (Hz)</source>
        <translation>%1 %2 (Гц)</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="73"/>
        <source>%1 %2 — Gauss–Markov (correlated) noise: %3</source>
        <translation>%1 %2 — шум Гаусса–Маркова (корельований): %3</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="75"/>
        <source>its standard deviation</source>
        <translation>його стандартне відхилення</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="76"/>
        <source>its correlation time</source>
        <translation>його час кореляції</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="78"/>
        <source>%1 %2 — sinusoidal disturbance (an oscillation): %3</source>
        <translation>%1 %2 — синусоїдальне збурення (коливання): %3</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="80"/>
        <source>its amplitude</source>
        <translation>його амплітуда</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="81"/>
        <source>its frequency</source>
        <translation>його частота</translation>
    </message>
    <message>
        <location filename="../ui/model/table2_columns.cpp" line="82"/>
        <source>%1 %2: a fitted parameter</source>
        <translation>%1 %2: підібраний параметр</translation>
    </message>
</context>
<context>
    <name>allanite::ui::BiasPanel</name>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="53"/>
        <source>Averaging time for a target accuracy ε:</source>
        <translation>Час усереднення для заданої точності ε:</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="54"/>
        <source>Target 1σ accuracy of the bias estimate, in the unit of the axis</source>
        <translation>Потрібна точність (1σ) оцінки зміщення, в одиницях осі</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="55"/>
        <source>Monte Carlo check</source>
        <translation>Перевірка Монте-Карло</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="56"/>
        <source>Simulate many realisations of the selected fitted model, estimate the bias by averaging over τ, and compare the variance of that estimate with σ²_A(τ) (the paper&apos;s claim)</source>
        <translation>Змоделювати багато реалізацій вибраної підібраної моделі, оцінити зміщення усередненням за τ і порівняти дисперсію цієї оцінки з σ²_A(τ) (твердження статті)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="80"/>
        <source>Run</source>
        <translation>Запис</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="80"/>
        <source>Axis</source>
        <translation>Вісь</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="80"/>
        <source>τ_opt (s)</source>
        <translation>τ_opt (с)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="80"/>
        <source>σ²_min ((%1)²)</source>
        <translation>σ²_min ((%1)²)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="81"/>
        <source>σ_min (%1)</source>
        <translation>σ_min (%1)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="81"/>
        <source>Note</source>
        <translation>Примітка</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="101"/>
        <source>τ (s)</source>
        <translation>τ (с)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="101"/>
        <source>Var. of the bias estimate</source>
        <translation>Дисп. оцінки зміщення</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="101"/>
        <source>σ²_A(τ) of the model</source>
        <translation>σ²_A(τ) моделі</translation>
    </message>
    <message>
        <location filename="../ui/widgets/bias_panel.cpp" line="101"/>
        <source>Ratio</source>
        <translation>Відношення</translation>
    </message>
</context>
<context>
    <name>allanite::ui::DataPanel</name>
    <message>
        <location filename="../ui/widgets/data_panel.cpp" line="66"/>
        <source>Run / axis</source>
        <translation>Запис / вісь</translation>
    </message>
    <message>
        <location filename="../ui/widgets/data_panel.cpp" line="66"/>
        <source>Samples</source>
        <translation>Відліки</translation>
    </message>
    <message>
        <location filename="../ui/widgets/data_panel.cpp" line="66"/>
        <source>Rate · duration</source>
        <translation>Частота · тривалість</translation>
    </message>
    <message>
        <location filename="../ui/widgets/data_panel.cpp" line="67"/>
        <source>Tick runs and axes to show them on the plots; select a run to draw its fit components</source>
        <translation>Позначте записи й осі, щоб показати їх на графіках; виберіть запис, щоб побачити складові його моделі</translation>
    </message>
</context>
<context>
    <name>allanite::ui::ExportController</name>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="33"/>
        <source>cannot write the file: %1</source>
        <translation>не вдалося записати файл: %1</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="53"/>
        <source>PDF report (*.pdf);;HTML report (*.html)</source>
        <translation>Звіт PDF (*.pdf);;Звіт HTML (*.html)</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="55"/>
        <source>CSV (*.csv);;JSON (*.json)</source>
        <translation>CSV (*.csv);;JSON (*.json)</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="56"/>
        <source>Kalibr IMU file (*.yaml)</source>
        <translation>Файл IMU для Kalibr (*.yaml)</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="57"/>
        <source>Allanite project (*.allanite)</source>
        <translation>Проєкт Allanite (*.allanite)</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="59"/>
        <source>Export</source>
        <translation>Експорт</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="63"/>
        <source>Project data</source>
        <translation>Дані проєкту</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="64"/>
        <source>Relink…</source>
        <translation>Перепривʼязати…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="65"/>
        <source>Use the stored results</source>
        <translation>Використати збережені результати</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="72"/>
        <source>Allanite</source>
        <translation>Allanite</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="80"/>
        <source>Open project</source>
        <translation>Відкрити проєкт</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="116"/>
        <source>Export &amp;report…</source>
        <translation>Експортувати з&amp;віт…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="117"/>
        <source>PDF or HTML report: provenance, settings, plots, coefficients, bias accuracy</source>
        <translation>Звіт PDF або HTML: походження даних, налаштування, графіки, коефіцієнти, точність зміщення</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="118"/>
        <source>Export c&amp;urves…</source>
        <translation>Експортувати &amp;криві…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="119"/>
        <source>Every curve point with its interval, α and edf, as CSV or JSON</source>
        <translation>Кожна точка кривої з інтервалом, α та edf, як CSV або JSON</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="120"/>
        <source>Export coe&amp;fficients…</source>
        <translation>Експортувати ко&amp;ефіцієнти…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="121"/>
        <source>Export &amp;Kalibr imu.yaml…</source>
        <translation>Експортувати imu.yaml для &amp;Kalibr…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="122"/>
        <source>&amp;Save project…</source>
        <translation>&amp;Зберегти проєкт…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="123"/>
        <source>Open &amp;project…</source>
        <translation>Відкрити &amp;проєкт…</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="182"/>
        <source>no hash of the loaded file</source>
        <translation>немає хешу завантаженого файлу</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="205"/>
        <source>Writing the report</source>
        <translation>Запис звіту</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="211"/>
        <source>The report was not written: another job is running. Export it again when that job has ended.</source>
        <translation>Звіт не записано: виконується інше завдання. Експортуйте його знову, коли те завдання завершиться.</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="236"/>
        <source>Kalibr needs gyroscope axes in rad/s and accelerometer axes in m/s² (import with SI units)</source>
        <translation>Kalibr потребує осей гіроскопа в рад/с і осей акселерометра в м/с² (імпортуйте з одиницями SI)</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="270"/>
        <source>The data file %1 of the project was not found.</source>
        <translation>Файл даних %1 проєкту не знайдено.</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="271"/>
        <source>The data file %1 changed since the project was saved (its SHA-256 differs).</source>
        <translation>Файл даних %1 змінився після збереження проєкту (його SHA-256 інший).</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="276"/>
        <source>the project has no stored results</source>
        <translation>у проєкті немає збережених результатів</translation>
    </message>
    <message>
        <location filename="../ui/export/export_controller.cpp" line="284"/>
        <source>Locate %1</source>
        <translation>Знайти %1</translation>
    </message>
</context>
<context>
    <name>allanite::ui::ImportDialog</name>
    <message numerus="yes">
        <location filename="../ui/dialogs/import_dialog.cpp" line="88"/>
        <source>Import %n log(s)</source>
        <translation>
            <numerusform>Імпорт %n журналу</numerusform>
            <numerusform>Імпорт %n журналів</numerusform>
            <numerusform>Імпорт %n журналів</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="94"/>
        <source>Each file becomes a run: %1</source>
        <translation>Кожен файл стає окремим записом: %1</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="114"/>
        <source>Reading</source>
        <translation>Читання</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="117"/>
        <location filename="../ui/dialogs/import_dialog.cpp" line="399"/>
        <source>Auto-detect</source>
        <translation>Автовизначення</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="118"/>
        <source>Comma</source>
        <translation>Кома</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="119"/>
        <source>Semicolon</source>
        <translation>Крапка з комою</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="120"/>
        <source>Tab</source>
        <translation>Табуляція</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="121"/>
        <source>Whitespace</source>
        <translation>Пробіли</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="122"/>
        <source>Delimiter:</source>
        <translation>Роздільник:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="123"/>
        <source>Decimal comma (1,5 = 1.5)</source>
        <translation>Десяткова кома (1,5 = 1.5)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="126"/>
        <source>Rate (sensor output, e.g. m/s² or °/s)</source>
        <translation>Швидкість (вихід датчика, напр. м/с² або °/с)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="127"/>
        <source>Increment (Δv, Δθ per sample)</source>
        <translation>Приріст (Δv, Δθ за відлік)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="128"/>
        <source>Phase (integrated: velocity, angle)</source>
        <translation>Фаза (інтегрована: швидкість, кут)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="129"/>
        <source>Data kind:</source>
        <translation>Тип даних:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="133"/>
        <source>The column that holds the time stamps; none: the samples are equally spaced at the nominal rate</source>
        <translation>Стовпець із мітками часу; немає: відліки рівномірні з номінальною частотою</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="135"/>
        <source>Unit from the name (else s)</source>
        <translation>Одиниця з назви (інакше с)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="136"/>
        <source>s</source>
        <translation>с</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="137"/>
        <source>ms</source>
        <translation>мс</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="138"/>
        <source>µs</source>
        <translation>мкс</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="139"/>
        <source>ns</source>
        <translation>нс</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="142"/>
        <source>Time column:</source>
        <translation>Стовпець часу:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="145"/>
        <source>Nominal rate</source>
        <translation>Номінальна частота</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="146"/>
        <source>Take the sample period from a nominal rate; a time column, if any, is still checked for gaps</source>
        <translation>Брати період дискретизації з номінальної частоти; стовпець часу, якщо є, однаково перевіряється на пропуски</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="168"/>
        <source>Keep them (warn only)</source>
        <translation>Залишити (лише попередити)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="169"/>
        <source>Replace each by the running median</source>
        <translation>Замінити кожен ковзною медіаною</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="170"/>
        <source>Split into runs at each spike cluster</source>
        <translation>Розділити на прогони в кожному скупченні викидів</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="171"/>
        <source>A spike is a sample beyond k robust SD of the running median; every sample replaced or dropped is listed in the import log</source>
        <translation>Викид — відлік, що відхиляється від ковзної медіани більш ніж на k робастних СКВ; кожен замінений або вилучений відлік наведено в журналі імпорту</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="179"/>
        <source>k = </source>
        <translation>k = </translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="180"/>
        <source> robust SD</source>
        <translation> робастних СКВ</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="181"/>
        <source>Spike threshold in robust standard deviations (1.4826 × MAD); at least 3</source>
        <translation>Поріг викиду в робастних стандартних відхиленнях (1.4826 × MAD); щонайменше 3</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="193"/>
        <source>Spikes:</source>
        <translation>Викиди:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="200"/>
        <source>Note</source>
        <translation>Примітка</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="202"/>
        <source>Tick the columns to import as axes; SI value = raw × scale × unit factor (e.g. g → 9.80665 m/s²). An empty unit keeps the values as they are.</source>
        <translation>Позначте стовпці, які імпортувати як осі; значення в SI = сире × масштаб × множник одиниці (напр., g → 9,80665 м/с²). Порожня одиниця залишає значення як є.</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="352"/>
        <source>. Pick the time column above, or tick “Nominal rate” and give the sample rate.</source>
        <translation>. Виберіть стовпець часу вище або позначте «Номінальна частота» і задайте частоту дискретизації.</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="353"/>
        <source>&lt;b&gt;The importer cannot read the preview&lt;/b&gt; (line %1): %2</source>
        <translation>&lt;b&gt;Імпортер не може прочитати попередній перегляд&lt;/b&gt; (рядок %1): %2</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/dialogs/import_dialog.cpp" line="372"/>
        <source>Detected: &lt;b&gt;%1&lt;/b&gt;, %2, time “%3”, rate %4 Hz (from the first %n sample(s))</source>
        <translation>
            <numerusform>Виявлено: &lt;b&gt;%1&lt;/b&gt;, %2, час «%3», частота %4 Гц (з першого %n відліку)</numerusform>
            <numerusform>Виявлено: &lt;b&gt;%1&lt;/b&gt;, %2, час «%3», частота %4 Гц (з перших %n відліків)</numerusform>
            <numerusform>Виявлено: &lt;b&gt;%1&lt;/b&gt;, %2, час «%3», частота %4 Гц (з перших %n відліків)</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="398"/>
        <source>Auto-detect (found “%1”)</source>
        <translation>Автовизначення (знайдено «%1»)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="401"/>
        <source>None: equally spaced at the nominal rate</source>
        <translation>Немає: рівномірно з номінальною частотою</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="452"/>
        <source>guessed from the name: check</source>
        <translation>вгадано з назви: перевірте</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="453"/>
        <source>as last time for this header</source>
        <translation>як минулого разу для цього заголовка</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="491"/>
        <source>as is</source>
        <translation>як є</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="492"/>
        <source>The unit of the values in the file; empty: keep them as they are</source>
        <translation>Одиниця значень у файлі; порожня: залишити їх як є</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="523"/>
        <source>The preview cannot be read with these settings (see above).</source>
        <translation>З цими параметрами попередній перегляд не читається (див. вище).</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="538"/>
        <source>“%1” is not a unit Allanite knows for %2 data (column %3).</source>
        <translation>«%1» — невідома Allanite одиниця для даних типу «%2» (стовпець %3).</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="550"/>
        <source>No column is ticked for import.</source>
        <translation>Жоден стовпець не позначено для імпорту.</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="557"/>
        <source>With these units the accelerometers read |a| = %1 g at rest; a static accelerometer reads about 1 g. Check the units.</source>
        <translation>З цими одиницями акселерометри у спокої показують |a| = %1 g; нерухомий акселерометр показує близько 1 g. Перевірте одиниці.</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="155"/>
        <source>Rate:</source>
        <translation>Частота:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="157"/>
        <source>Stop at the first gap</source>
        <translation>Зупинитися на першому пропуску</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="158"/>
        <source>Split into gap-free runs</source>
        <translation>Розбити на записи без пропусків</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="159"/>
        <source>Ignore gaps (treat as equally spaced)</source>
        <translation>Ігнорувати пропуски (вважати рівномірними)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="160"/>
        <source>Gaps are time steps longer than 1.5 τ0; Allanite never interpolates</source>
        <translation>Пропуски — це кроки часу, довші за 1,5 τ0; Allanite ніколи не інтерполює</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="161"/>
        <source>Gaps:</source>
        <translation>Пропуски:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="162"/>
        <source>Analyse only the longest static stretch of each run</source>
        <translation>Аналізувати лише найдовшу нерухому ділянку кожного запуску</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="163"/>
        <source>Every run is checked for motion, level changes and handling; this cuts each run to its longest static stretch (the import log says what was left out)</source>
        <translation>Кожен запуск перевіряється на рух, зміни рівня та торкання; це обрізає кожен запуск до найдовшої нерухомої ділянки (журнал імпорту каже, що відкинуто)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="165"/>
        <source>Motion:</source>
        <translation>Рух:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="196"/>
        <source>Axes</source>
        <translation>Осі</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="200"/>
        <source>Column (import?)</source>
        <translation>Стовпець (імпортувати?)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="200"/>
        <source>Input unit</source>
        <translation>Вхідна одиниця</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="200"/>
        <source>Scale</source>
        <translation>Масштаб</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="211"/>
        <source>No import warnings in the preview</source>
        <translation>У попередньому перегляді немає попереджень імпорту</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="368"/>
        <source>time column “%1” (%2)</source>
        <translation>стовпець часу «%1» (%2)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="370"/>
        <source>no time column</source>
        <translation>без стовпця часу</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/dialogs/import_dialog.cpp" line="377"/>
        <source>Detected: &lt;b&gt;%1&lt;/b&gt; delimiter, %2, %3, rate %4 Hz (from the first %n line(s))</source>
        <translation>
            <numerusform>Визначено: роздільник &lt;b&gt;%1&lt;/b&gt;, %2, %3, частота %4 Гц (за першим %n рядком)</numerusform>
            <numerusform>Визначено: роздільник &lt;b&gt;%1&lt;/b&gt;, %2, %3, частота %4 Гц (за першими %n рядками)</numerusform>
            <numerusform>Визначено: роздільник &lt;b&gt;%1&lt;/b&gt;, %2, %3, частота %4 Гц (за першими %n рядками)</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="380"/>
        <source>header on line %1</source>
        <translation>заголовок у рядку %1</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="380"/>
        <source>no header</source>
        <translation>без заголовка</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/import_dialog.cpp" line="388"/>
        <source>line %1: %2</source>
        <translation>рядок %1: %2</translation>
    </message>
</context>
<context>
    <name>allanite::ui::JobStatusWidget</name>
    <message>
        <location filename="../ui/widgets/job_status_widget.cpp" line="23"/>
        <source>Cancel</source>
        <translation>Скасувати</translation>
    </message>
    <message>
        <location filename="../ui/widgets/job_status_widget.cpp" line="24"/>
        <source>Cancel the running job; the previous results stay</source>
        <translation>Скасувати поточне завдання; попередні результати збережуться</translation>
    </message>
</context>
<context>
    <name>allanite::ui::LogSourcePicker</name>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="32"/>
        <source>Topic (read?)</source>
        <translation>Топік (читати?)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="32"/>
        <source>Array (read?)</source>
        <translation>Масив (читати?)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="32"/>
        <source>Type</source>
        <translation>Тип</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="32"/>
        <source>Length</source>
        <translation>Довжина</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="32"/>
        <source>Rate (Hz)</source>
        <translation>Частота (Гц)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="38"/>
        <source>The first samples of the choice, in SI units</source>
        <translation>Перші відліки вибраного, в одиницях СІ</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="43"/>
        <source>&lt;b&gt;The log cannot be read:&lt;/b&gt; %1</source>
        <translation>&lt;b&gt;Журнал неможливо прочитати:&lt;/b&gt; %1</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="46"/>
        <source>%1: tick the topic to read (sensor_msgs/Imu gives gyro and accel axes in SI units)</source>
        <translation>%1: позначте топік для читання (sensor_msgs/Imu дає осі гіроскопа й акселерометра в одиницях СІ)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="48"/>
        <source>%1: tick the arrays to read; the time vector sets the stamps</source>
        <translation>%1: позначте масиви для читання; вектор часу задає мітки часу</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/log_source_picker.cpp" line="62"/>
        <source>%1 (time)</source>
        <translation>%1 (час)</translation>
    </message>
</context>
<context>
    <name>allanite::ui::MainWindow</name>
    <message>
        <location filename="../ui/main_window.cpp" line="68"/>
        <source>Q — quantization noise: σ falls with slope −1 (σ² = 3Q²/τ²)</source>
        <translation>Q — шум квантування: σ спадає з нахилом −1 (σ² = 3Q²/τ²)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="69"/>
        <source>N — velocity/angle random walk (white rate noise): slope −½ (σ² = N²/τ); read at τ = 1 s</source>
        <translation>N — випадкове блукання швидкості/кута (білий шум): нахил −½ (σ² = N²/τ); зчитується при τ = 1 с</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="70"/>
        <source>B — bias instability (flicker noise): flat part, slope 0 (σ² = (2 ln2/π)·B²)</source>
        <translation>B — нестабільність зміщення (фліккер-шум): пласка ділянка, нахил 0 (σ² = (2 ln2/π)·B²)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="71"/>
        <source>K — acceleration/rate random walk: slope +½ (σ² = K²τ/3); read at τ = 3 s</source>
        <translation>K — випадкове блукання прискорення/кутової швидкості: нахил +½ (σ² = K²τ/3); зчитується при τ = 3 с</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="72"/>
        <source>R — rate ramp (drift): slope +1 (σ² = R²τ²/2)</source>
        <translation>R — лінійний дрейф: нахил +1 (σ² = R²τ²/2)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="89"/>
        <location filename="../ui/main_window.cpp" line="109"/>
        <source>&lt; %1 (n.i.)</source>
        <translation>&lt; %1 (не визн.)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="168"/>
        <location filename="../ui/main_window.cpp" line="879"/>
        <source>Open logs</source>
        <translation>Відкрити журнали</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/main_window.cpp" line="169"/>
        <source>A session with %n run(s) is open. Add the %1 file(s) as runs, or replace the session?</source>
        <translation>
            <numerusform>Відкрито сеанс із %n записом. Додати файли (%1) як записи чи замінити сеанс?</numerusform>
            <numerusform>Відкрито сеанс із %n записами. Додати файли (%1) як записи чи замінити сеанс?</numerusform>
            <numerusform>Відкрито сеанс із %n записами. Додати файли (%1) як записи чи замінити сеанс?</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="173"/>
        <source>Add as runs</source>
        <translation>Додати як записи</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="174"/>
        <source>Replace</source>
        <translation>Замінити</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="227"/>
        <location filename="../ui/main_window.cpp" line="679"/>
        <source>%1 — Allanite</source>
        <translation>%1 — Allanite</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="366"/>
        <source>Set %1 region</source>
        <translation>Задати область %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="257"/>
        <source>%1 failed (%2): %3</source>
        <translation>%1: помилка (%2): %3</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="90"/>
        <location filename="../ui/main_window.cpp" line="110"/>
        <source>n.i.</source>
        <translation>не визн.</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="117"/>
        <source>%1 — not adequate</source>
        <translation>%1 — неадекватна</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="124"/>
        <source>The model describes the curve: χ²/dof %1, p = %2, %3 % of the points inside its 95 % band</source>
        <translation>Модель описує криву: χ²/ст. св. %1, p = %2, %3 % точок у її 95 % смузі</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="125"/>
        <source>The model does not describe the curve: χ²/dof %1, p = %2, %3 % of the points inside its 95 % band; σ inflated by √(χ²/dof)</source>
        <translation>Модель не описує криву: χ²/ст. св. %1, p = %2, %3 % точок у її 95 % смузі; σ збільшено в √(χ²/ст. св.) раза</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="130"/>
        <source>%1–%2 s</source>
        <translation>%1–%2 с</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="131"/>
        <source>Misfit at τ: %1</source>
        <translation>Невідповідність при τ: %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="133"/>
        <source>Fit range τ ≥ %1 s: %2</source>
        <translation>Діапазон підгонки τ ≥ %1 с: %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="134"/>
        <source>Refitted with the paper&apos;s relative weights: the GLS fit left the data</source>
        <translation>Перепідігнано з відносними вагами статті: підгонка УНК пройшла повз дані</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="135"/>
        <location filename="../ui/main_window.cpp" line="1116"/>
        <source>Model selection: %1</source>
        <translation>Вибір моделі: %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="259"/>
        <source>%1

(error: %2)</source>
        <translation>%1

(помилка: %2)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="272"/>
        <source>%1 cancelled; the previous results are kept</source>
        <translation>%1: скасовано; попередні результати збережено</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="290"/>
        <source>no fit</source>
        <translation>немає підгонки</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="296"/>
        <source>unreachable: the floor is σ_min = %1 %2</source>
        <translation>недосяжно: нижня межа σ_min = %1 %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="297"/>
        <source>average for τ ≥ %1 s</source>
        <translation>усереднюйте τ ≥ %1 с</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="446"/>
        <source>Weighted fit</source>
        <translation>Зважена підгонка</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="446"/>
        <source>Paper&apos;s fit</source>
        <translation>Підгонка за статтею</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="504"/>
        <source>Fit %1</source>
        <translation>Підбирати %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="505"/>
        <source>Do not fit %1</source>
        <translation>Не підбирати %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="522"/>
        <source>Select terms automatically</source>
        <translation>Вибирати складові автоматично</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="522"/>
        <source>Fit the ticked terms only</source>
        <translation>Підганяти лише позначені складові</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="680"/>
        <source>Allanite</source>
        <translation>Allanite</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="681"/>
        <source>Allan deviation</source>
        <translation>Девіація Аллана</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="682"/>
        <source>Time series</source>
        <translation>Часовий ряд</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="683"/>
        <source>&amp;Open logs…</source>
        <translation>&amp;Відкрити журнали…</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="684"/>
        <source>Open one or more sensor logs; each file becomes a run (Ctrl+O)</source>
        <translation>Відкрити один або кілька журналів датчика; кожен файл стає записом (Ctrl+O)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="685"/>
        <source>Open &amp;demo session</source>
        <translation>Відкрити &amp;демонстраційний сеанс</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="686"/>
        <source>Three simulated 3-hour runs of a 3-axis MEMS accelerometer (Ctrl+D)</source>
        <translation>Три змодельовані 3-годинні записи 3-осьового МЕМС-акселерометра (Ctrl+D)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="687"/>
        <source>&amp;Export plot…</source>
        <translation>&amp;Експортувати графік…</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="688"/>
        <source>Save the Allan plot as PNG, SVG or PDF (Ctrl+E)</source>
        <translation>Зберегти графік Аллана як PNG, SVG або PDF (Ctrl+E)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="689"/>
        <source>&amp;Quit</source>
        <translation>Ви&amp;йти</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="690"/>
        <source>&amp;Copy table</source>
        <translation>&amp;Копіювати таблицю</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="691"/>
        <source>Copy the visible results table as TSV and HTML (Ctrl+Shift+C)</source>
        <translation>Копіювати видиму таблицю результатів як TSV і HTML (Ctrl+Shift+C)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="692"/>
        <source>Show &amp;classic curve beside robust</source>
        <translation>Показувати &amp;класичну криву поруч із робастною</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="693"/>
        <source>With robust curves, draw the classic curve lighter behind each robust one (never fitted)</source>
        <translation>За робастних кривих малювати світлішу класичну криву позаду кожної робастної (не апроксимується)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="694"/>
        <source>Slope &amp;guides</source>
        <translation>Лінії &amp;нахилу</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="695"/>
        <source>Show the −1, −½, 0, +½, +1 slope lines with their IEEE read-offs; drag a line to move it (G)</source>
        <translation>Показати лінії нахилу −1, −½, 0, +½, +1 зі зчитуванням за IEEE; перетягніть лінію, щоб її пересунути (G)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="696"/>
        <source>Model &amp;components</source>
        <translation>&amp;Складові моделі</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="697"/>
        <source>Draw each noise term of the selected run&apos;s fit as a dashed line (C)</source>
        <translation>Показати кожну складову шуму моделі вибраного запису штриховою лінією (C)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="698"/>
        <source>&amp;Fitted model</source>
        <translation>&amp;Підібрана модель</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="699"/>
        <source>Draw the fitted noise model over each curve (F)</source>
        <translation>Показати підібрану модель шуму над кожною кривою (F)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="700"/>
        <source>&amp;Weighted fit (GLS)</source>
        <translation>&amp;Зважена підгонка (УМНК)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="701"/>
        <source>Weights from each point&apos;s confidence interval instead of the paper&apos;s iterative least squares</source>
        <translation>Ваги з довірчого інтервалу кожної точки замість ітеративних найменших квадратів зі статті</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="702"/>
        <source>&amp;Robust Allan variance</source>
        <translation>&amp;Робастна дисперсія Аллана</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="703"/>
        <source>ADEV/OADEV by a robust M-estimator that resists spikes and heavy tails, with its own intervals; the fit uses it</source>
        <translation>ADEV/OADEV робастним M-оцінювачем, стійким до викидів і важких хвостів, з власними інтервалами; підгонка використовує її</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="704"/>
        <source>&amp;Datasheet units</source>
        <translation>Одиниці &amp;довідника</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="705"/>
        <source>Show the tables in datasheet units (µg/√Hz, °/√h, ...) instead of SI (U)</source>
        <translation>Показувати таблиці в одиницях довідкових даних (µg/√Гц, °/√год, ...) замість SI (U)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="706"/>
        <source>&amp;Reset zoom</source>
        <translation>&amp;Скинути масштаб</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="707"/>
        <source>Fit the axes to the data (Home)</source>
        <translation>Підлаштувати осі під дані (Home)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="708"/>
        <source>&amp;Proposed regions</source>
        <translation>&amp;Запропоновані області</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="709"/>
        <source>Proposed</source>
        <translation>Пропозиція</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="710"/>
        <source>Show where each fitted term dominates the selected run&apos;s model as dotted bands: a proposal for the weighting regions (P)</source>
        <translation>Показати пунктирними смугами, де кожна підібрана складова переважає в моделі вибраного запису: пропозиція областей зважування (P)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="712"/>
        <source>A&amp;dopt proposed regions</source>
        <translation>Пр&amp;ийняти запропоновані області</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="713"/>
        <source>Adopt</source>
        <translation>Прийняти</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="714"/>
        <source>Take the proposed bands of Q…R as each pane&apos;s weighting regions (with the model&apos;s terms) and refit; then drag their edges with a region tool</source>
        <translation>Взяти запропоновані смуги Q…R як області зважування кожної панелі (зі складовими моделі) і перепідігнати; далі перетягуйте їхні межі інструментом області</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="716"/>
        <source>&amp;Select terms automatically</source>
        <translation>&amp;Вибирати складові автоматично</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="717"/>
        <source>Start from the ticked terms and add Q, R, a Gauss–Markov term or a sinusoid where the data ask for them (the lowest BIC among the adequate sets; weighted fit without regions only); off: fit exactly the ticked terms</source>
        <translation>Почати з позначених складових і додати Q, R, складову Гаусса–Маркова або синусоїду там, де цього вимагають дані (найменший BIC серед адекватних наборів; лише зважена підгонка без областей); вимкнено: підганяти саме позначені складові</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="720"/>
        <source>Analyse &amp;static segment only</source>
        <translation>Аналізувати лише &amp;нерухому ділянку</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="721"/>
        <source>The motion check found the sensor moving: import the files again with each run cut to its longest static stretch</source>
        <translation>Перевірка руху виявила, що датчик рухався: імпортувати файли знову, обрізавши кожен запуск до найдовшої нерухомої ділянки</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="723"/>
        <source>Analyse static segment only</source>
        <translation>Аналізувати лише нерухому ділянку</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="725"/>
        <source>&amp;About Allanite</source>
        <translation>&amp;Про Allanite</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="726"/>
        <source>&amp;Preferences…</source>
        <translation>&amp;Параметри…</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="727"/>
        <source>About &amp;Qt</source>
        <translation>Про &amp;Qt</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="728"/>
        <source>&amp;Undo</source>
        <translation>&amp;Скасувати</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="729"/>
        <source>&amp;Redo</source>
        <translation>&amp;Повторити</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="730"/>
        <source>&amp;File</source>
        <translation>&amp;Файл</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="731"/>
        <source>Open &amp;recent</source>
        <translation>&amp;Недавні</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="732"/>
        <source>&amp;Edit</source>
        <translation>&amp;Редагування</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="733"/>
        <source>&amp;View</source>
        <translation>&amp;Вигляд</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="734"/>
        <source>&amp;Theme</source>
        <translation>&amp;Тема</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="735"/>
        <source>&amp;Language</source>
        <translation>&amp;Мова</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="736"/>
        <source>&amp;Analysis</source>
        <translation>&amp;Аналіз</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="737"/>
        <source>&amp;Help</source>
        <translation>&amp;Довідка</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="738"/>
        <source>System</source>
        <translation>Системна</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="738"/>
        <source>Light</source>
        <translation>Світла</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="738"/>
        <source>Dark</source>
        <translation>Темна</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="740"/>
        <source>System language</source>
        <translation>Мова системи</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="742"/>
        <source>Main toolbar</source>
        <translation>Головна панель інструментів</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="743"/>
        <source>Plot tools</source>
        <translation>Інструменти графіка</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="744"/>
        <source>Data</source>
        <translation>Дані</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="745"/>
        <source>Results</source>
        <translation>Результати</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="746"/>
        <source>Table 2 (run to run)</source>
        <translation>Таблиця 2 (між записами)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="747"/>
        <source>Bias accuracy</source>
        <translation>Точність зміщення</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="748"/>
        <source>Regions</source>
        <translation>Області</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="749"/>
        <source>Import log</source>
        <translation>Журнал імпорту</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="750"/>
        <source>What the importer reported about the opened files appears here</source>
        <translation>Тут з’являється те, що імпортер повідомив про відкриті файли</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="751"/>
        <source>Statistic: ADEV non-overlapping, OADEV overlapping Allan, MDEV modified, TDEV time, HDEV/OHDEV Hadamard, TOTDEV total</source>
        <translation>Статистика: ADEV без перекриття, OADEV Аллана з перекриттям, MDEV модифікована, TDEV часова, HDEV/OHDEV Адамара, TOTDEV повна</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="752"/>
        <source>Octave τ</source>
        <translation>τ за октавами</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1160"/>
        <source>Model</source>
        <translation>Модель</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1179"/>
        <location filename="../ui/main_window.cpp" line="1184"/>
        <source>not in this run&apos;s model</source>
        <translation>немає в моделі цього запису</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1202"/>
        <source>model not adequate</source>
        <translation>модель неадекватна</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1217"/>
        <source>no fit for this run</source>
        <translation>для цього запису немає підгонки</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1241"/>
        <source>no run has a value</source>
        <translation>жоден запис не має значення</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1246"/>
        <source>no value</source>
        <translation>немає значення</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1246"/>
        <source>needs two runs or more with a value</source>
        <translation>потрібно щонайменше два записи зі значенням</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1248"/>
        <source>mean of every run&apos;s estimate; identified in %1 of %2 runs</source>
        <translation>середнє оцінок усіх записів; визначено в %1 з %2 записів</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1257"/>
        <source>pooled (p = %1)</source>
        <translation>об’єднана (p = %1)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1258"/>
        <source>pooled</source>
        <translation>об’єднана</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1260"/>
        <source>%1: p = %2 (χ² %3, %4 dof)</source>
        <translation>%1: p = %2 (χ² %3, %4 ст. св.)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1273"/>
        <source>not in the pooled fit</source>
        <translation>немає в об’єднаній підгонці</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1286"/>
        <source>no minimum in the pooled model</source>
        <translation>об’єднана модель не має мінімуму</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1365"/>
        <source> — non-Gaussian differences: its interval is unreliable</source>
        <translation> — негаусові різниці: її інтервал ненадійний</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1416"/>
        <source>Logs (*.csv *.txt *.tsv *.dat *.log *.gz *.bag *.db3 *.mcap *.h5 *.hdf5 *.mat);;All files (*)</source>
        <translation>Журнали (*.csv *.txt *.tsv *.dat *.log *.gz *.bag *.db3 *.mcap *.h5 *.hdf5 *.mat);;Усі файли (*)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="752"/>
        <source>Many τ (~20/decade)</source>
        <translation>Багато τ (~20 на декаду)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="752"/>
        <source>All τ</source>
        <translation>Усі τ</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="752"/>
        <source>Decade τ (1-2-4)</source>
        <translation>τ за декадами (1-2-4)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="754"/>
        <source>Which averaging times τ = m·τ0 to evaluate</source>
        <translation>Для яких часів усереднення τ = m·τ0 обчислювати</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="755"/>
        <source>CI 68.3 %</source>
        <translation>ДІ 68,3 %</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="755"/>
        <source>CI 90 %</source>
        <translation>ДІ 90 %</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="755"/>
        <source>CI 95 %</source>
        <translation>ДІ 95 %</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="755"/>
        <source>CI 99 %</source>
        <translation>ДІ 99 %</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="757"/>
        <source>Two-sided χ² confidence level of each point (EDF after Greenhall &amp; Riley)</source>
        <translation>Двобічний довірчий рівень χ² кожної точки (EDF за Greenhall і Riley)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="758"/>
        <source>Hide CIs</source>
        <translation>Сховати ДІ</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="758"/>
        <source>Error bars</source>
        <translation>Планки похибок</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="758"/>
        <source>Band</source>
        <translation>Смуга</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="760"/>
        <source>How the confidence intervals are drawn</source>
        <translation>Як показувати довірчі інтервали</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="761"/>
        <source> Region: </source>
        <translation> Область: </translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="762"/>
        <source>Pan</source>
        <translation>Зсув</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="763"/>
        <source>Drag to pan, wheel to zoom (Alt+0)</source>
        <translation>Перетягуйте для зсуву, коліщатко — масштаб (Alt+0)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="767"/>
        <source>Drag across the plot to set the τ band fitted by this term (Alt+%1). %2</source>
        <translation>Протягніть по графіку, щоб задати смугу τ для цієї складової (Alt+%1). %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="770"/>
        <source>Fit term %1</source>
        <translation>Підбирати складову %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="834"/>
        <source>Simulating the demo session</source>
        <translation>Моделювання демонстраційного сеансу</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="842"/>
        <source>Demo session ready in %1 s</source>
        <translation>Демонстраційний сеанс готовий за %1 с</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/main_window.cpp" line="865"/>
        <source>%n files</source>
        <translation>
            <numerusform>%n файл</numerusform>
            <numerusform>%n файли</numerusform>
            <numerusform>%n файлів</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="867"/>
        <source>Importing %1</source>
        <translation>Імпорт %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="878"/>
        <source>Not added: %1</source>
        <translation>Не додано: %1</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/main_window.cpp" line="887"/>
        <source>Loaded %1 (%n import warning(s))</source>
        <translation>
            <numerusform>Завантажено %1 (%n попередження імпорту)</numerusform>
            <numerusform>Завантажено %1 (%n попередження імпорту)</numerusform>
            <numerusform>Завантажено %1 (%n попереджень імпорту)</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/main_window.cpp" line="917"/>
        <source>%1: %2 rows, %3 Hz, %4 delimiter, %n warning(s)</source>
        <translation>
            <numerusform>%1: %2 рядків, %3 Гц, роздільник %4, %n попередження</numerusform>
            <numerusform>%1: %2 рядків, %3 Гц, роздільник %4, %n попередження</numerusform>
            <numerusform>%1: %2 рядків, %3 Гц, роздільник %4, %n попереджень</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="922"/>
        <source>  line %1: %2</source>
        <translation>  рядок %1: %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="923"/>
        <source>  … and %1 more</source>
        <translation>  … і ще %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="926"/>
        <source>  line %1: axis &apos;%2&apos; spike %3 dropped</source>
        <translation>  рядок %1: вісь «%2», викид %3 відкинуто</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="927"/>
        <source>  line %1: axis &apos;%2&apos; spike %3 replaced by %4</source>
        <translation>  рядок %1: вісь «%2», викид %3 замінено на %4</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="946"/>
        <source>Computing %1</source>
        <translation>Обчислення %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="976"/>
        <source>%1 · %2: %3 realisations of the fitted model</source>
        <translation>%1 · %2: %3 реалізацій підібраної моделі</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="979"/>
        <source>Monte Carlo check</source>
        <translation>Перевірка Монте-Карло</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1022"/>
        <source>%1 of %2 curves fitted in %3 ms</source>
        <translation>Підібрано %1 з %2 кривих за %3 мс</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1077"/>
        <source>Refitting</source>
        <translation>Перепідгонка</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1103"/>
        <source>Adopt proposed regions</source>
        <translation>Прийняти запропоновані області</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1110"/>
        <source>off</source>
        <translation>вимкнено</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1111"/>
        <source>on, not applied (paper&apos;s method)</source>
        <translation>увімкнено, не застосовано (метод статті)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1112"/>
        <source>on</source>
        <translation>увімкнено</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1113"/>
        <source>Requested terms: %1 · Model selection: %2</source>
        <translation>Запитані складові: %1 · Вибір моделі: %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1114"/>
        <source> · Fitted models: %1</source>
        <translation> · Підібрані моделі: %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1153"/>
        <source>Run</source>
        <translation>Запис</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1160"/>
        <source>τ_opt (s)</source>
        <translation>τ_opt (с)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1160"/>
        <source>σ_min (%1)</source>
        <translation>σ_min (%1)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1160"/>
        <source>χ²/dof</source>
        <translation>χ²/ст. св.</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1195"/>
        <source>eq. 11 (N, B, K)</source>
        <translation>рівн. 11 (N, B, K)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1198"/>
        <source>no minimum: τ_opt ≥ %1 s</source>
        <translation>мінімуму немає: τ_opt ≥ %1 с</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1199"/>
        <source>no minimum in the model</source>
        <translation>у моделі немає мінімуму</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1232"/>
        <source>mean</source>
        <translation>середнє</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1232"/>
        <source>CI low (%1 %)</source>
        <translation>ДІ нижня (%1 %)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1233"/>
        <source>CI high (%1 %)</source>
        <translation>ДІ верхня (%1 %)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1233"/>
        <source>SD (run to run)</source>
        <translation>СКВ (між записами)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1344"/>
        <source>τ = %1 s   σ = %2</source>
        <translation>τ = %1 с   σ = %2</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1360"/>
        <source>   %1 · %2: σ(%3 s) = %4, local slope %5</source>
        <translation>   %1 · %2: σ(%3 с) = %4, локальний нахил %5</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1377"/>
        <source>Unknown image type: use .png, .svg or .pdf</source>
        <translation>Невідомий тип зображення: використовуйте .png, .svg або .pdf</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1403"/>
        <location filename="../ui/main_window.cpp" line="1409"/>
        <source>Export plot</source>
        <translation>Експорт графіка</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1404"/>
        <source>PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)</source>
        <translation>Зображення PNG (*.png);;Рисунок SVG (*.svg);;Документ PDF (*.pdf)</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1410"/>
        <source>Saved %1</source>
        <translation>Збережено %1</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1415"/>
        <source>Open sensor logs</source>
        <translation>Відкрити журнали датчиків</translation>
    </message>
    <message numerus="yes">
        <location filename="../ui/main_window.cpp" line="1451"/>
        <source>%1 + %n more</source>
        <translation>
            <numerusform>%1 і ще %n</numerusform>
            <numerusform>%1 і ще %n</numerusform>
            <numerusform>%1 і ще %n</numerusform>
        </translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1474"/>
        <source>About Allanite</source>
        <translation>Про Allanite</translation>
    </message>
    <message>
        <location filename="../ui/main_window.cpp" line="1475"/>
        <source>&lt;h3&gt;Allanite %1&lt;/h3&gt;&lt;p&gt;An Allan-variance workbench for inertial sensors: Allan-family statistics with confidence intervals, the five-term IEEE noise model, and the optimal bias-averaging time after A. V. Rudyk.&lt;/p&gt;&lt;p&gt;Licence: GNU General Public License, version 3 or later.&lt;/p&gt;&lt;p&gt;Built with Qt %2, QCustomPlot, Eigen, Boost.Math and FFTW.&lt;/p&gt;</source>
        <translation>&lt;h3&gt;Allanite %1&lt;/h3&gt;&lt;p&gt;Робоче місце аналізу варіації Аллана для інерціальних датчиків: статистики сімейства Аллана з довірчими інтервалами, п’ятискладова модель шуму IEEE та оптимальний час усереднення зміщення за О. В. Рудиком.&lt;/p&gt;&lt;p&gt;Ліцензія: GNU General Public License, версія 3 або новіша.&lt;/p&gt;&lt;p&gt;Зібрано з Qt %2, QCustomPlot, Eigen, Boost.Math і FFTW.&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>allanite::ui::RegionPanel</name>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="56"/>
        <source>Remove %1 region</source>
        <translation>Вилучити область %1</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="61"/>
        <source>Remove all regions</source>
        <translation>Вилучити всі області</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="66"/>
        <source>Term</source>
        <translation>Складова</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="66"/>
        <source>τ min (s)</source>
        <translation>τ мін (с)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="66"/>
        <source>τ max (s)</source>
        <translation>τ макс (с)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="66"/>
        <source>Applies to</source>
        <translation>Стосується</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="66"/>
        <source>Curves fitted with it</source>
        <translation>Криві, що апроксимуються з нею</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="67"/>
        <source>Remove</source>
        <translation>Вилучити</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="68"/>
        <source>Remove the selected region: its term is fitted outside all regions again</source>
        <translation>Вилучити вибрану область: її складову знову підбиратимуть поза всіма областями</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="69"/>
        <source>Remove all</source>
        <translation>Вилучити всі</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="70"/>
        <source>Double-click a bound to edit it; drag on a plot pane with a term selected to draw a region for that pane&apos;s quantity; “Applies to” narrows it to one axis (every run)</source>
        <translation>Двічі клацніть межу, щоб змінити її; з вибраним членом протягніть на панелі графіка, щоб задати область для величини цієї панелі; «Стосується» звужує її до однієї осі (у кожному запуску)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="82"/>
        <source>Every curve</source>
        <translation>Усі криві</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="86"/>
        <source>%1: all axes</source>
        <translation>%1: усі осі</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="91"/>
        <source>%1 only (every run)</source>
        <translation>лише %1 (кожен запуск)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="121"/>
        <source>%1 region</source>
        <translation>Область %1</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="132"/>
        <source>Which curves this band is fitted on</source>
        <translation>На яких кривих апроксимується ця смуга</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="141"/>
        <source>none (narrower bands replace it)</source>
        <translation>жодна (її замінюють вужчі смуги)</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="159"/>
        <source>Apply %1 region to other curves</source>
        <translation>Застосувати область %1 до інших кривих</translation>
    </message>
    <message>
        <location filename="../ui/widgets/region_panel.cpp" line="174"/>
        <source>Edit %1 region</source>
        <translation>Змінити область %1</translation>
    </message>
</context>
<context>
    <name>allanite::ui::ResultTable</name>
    <message>
        <location filename="../ui/widgets/result_table.cpp" line="20"/>
        <source>Copy table (TSV and HTML)</source>
        <translation>Копіювати таблицю (TSV і HTML)</translation>
    </message>
</context>
<context>
    <name>allanite::ui::SettingsDialog</name>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="16"/>
        <source>Preferences</source>
        <translation>Параметри</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="19"/>
        <source>System</source>
        <translation>Системна</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="19"/>
        <source>Light</source>
        <translation>Світла</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="19"/>
        <source>Dark</source>
        <translation>Темна</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="20"/>
        <source>Theme:</source>
        <translation>Тема:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="22"/>
        <source>System language</source>
        <translation>Мова системи</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="25"/>
        <source>Language:</source>
        <translation>Мова:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="27"/>
        <source>SI (m/s², rad/s, …)</source>
        <translation>SI (м/с², рад/с, …)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="27"/>
        <source>Datasheet (µg/√Hz, °/√h, …)</source>
        <translation>Довідкові (µg/√Гц, °/√год, …)</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="28"/>
        <source>Table units:</source>
        <translation>Одиниці в таблицях:</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="33"/>
        <source>PNG exports are drawn at this multiple of the 1200 × 800 plot size</source>
        <translation>PNG експортується з цим множником розміру графіка 1200 × 800</translation>
    </message>
    <message>
        <location filename="../ui/dialogs/settings_dialog.cpp" line="34"/>
        <source>PNG export scale:</source>
        <translation>Масштаб експорту PNG:</translation>
    </message>
</context>
<context>
    <name>allanite::ui::TimeSeriesView</name>
    <message>
        <location filename="../ui/plot/time_series_view.cpp" line="96"/>
        <location filename="../ui/plot/time_series_view.cpp" line="166"/>
        <source>Time (s)</source>
        <translation>Час (с)</translation>
    </message>
    <message>
        <location filename="../ui/plot/time_series_view.cpp" line="168"/>
        <source>Sample (SI)</source>
        <translation>Відлік (SI)</translation>
    </message>
    <message>
        <location filename="../ui/plot/time_series_view.cpp" line="173"/>
        <source>Sample (%1)</source>
        <translation>Відлік (%1)</translation>
    </message>
</context>
</TS>
